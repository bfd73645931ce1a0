// Optimizer panel: settings, progress counts, the objective-history sparkline and the status
// sentence.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "ui/panels/panels.hpp"
#include "ui/render/format.hpp"
#include "ui/render/theme.hpp"

namespace rotorhq::ui {
namespace {

// One glyph per value (the last `w` values), scaled between their minimum and maximum.
void Sparkline(CellView& v, int x, int y, int w, const std::vector<double>& values, const Glyphs& g,
               Style st) {
  if (w <= 0 || values.empty()) return;
  const std::size_t n = std::min(values.size(), static_cast<std::size_t>(w));
  const auto first = values.end() - static_cast<std::ptrdiff_t>(n);
  double lo = *std::min_element(first, values.end()), hi = *std::max_element(first, values.end());
  for (std::size_t i = 0; i < n; ++i) {
    const double val = *(first + static_cast<std::ptrdiff_t>(i));
    int k = 3;
    if (hi > lo && std::isfinite(val))
      k = static_cast<int>(std::lround((val - lo) / (hi - lo) * 7));
    v.Set(x + static_cast<int>(i), y, g.spark[std::clamp(k, 0, 7)], st);
  }
}

}  // namespace

void DrawOptimizerPanel(const Snapshot& s, CellView view, Frame frame) {
  const bool uni = s.display.unicode;
  const Theme& th = ThemeFor(s.display.color);
  const Glyphs& gl = GlyphsFor(uni);
  const OptimizerView& o = s.optimizer;
  const Rect in = DrawFrame(view, frame, "Optimizer", th, gl);
  int tag_edge = view.width() - (frame == Frame::kBox ? 2 : 1);
  FrameTag(view, o.state, o.available ? th.busy : th.dim, tag_edge);
  if (in.empty()) return;
  CellView v = view.Sub(in);
  const int W = v.width(), H = v.height();
  const int lw = 11;
  int y = 0;
  auto line = [&](const std::string& label, const std::string& value, Style st) {
    if (y >= H) return;
    v.Text(0, y, PadRight(label, lw), th.label);
    v.Text(lw, y, Disp(value, uni), st, W - lw);
    ++y;
  };
  const int room = W - lw;
  // Each line in the longest of its forms that fits whole.
  auto best = [&](std::initializer_list<std::string> forms) {
    std::string last;
    for (const std::string& f : forms) {
      last = Disp(f, uni);
      if (TextWidth(last) <= room) return last;
    }
    return FitWords(last, room);
  };
  line("algorithm", best({fmt::format("{}  (a cycles)", o.algorithm), o.algorithm}), th.normal);
  const std::string grad =
      o.roll_gradient == o.pitch_gradient
          ? o.roll_gradient
          : fmt::format("roll {}, pitch {}", o.roll_gradient, o.pitch_gradient);
  line("gradient",
       best({o.gradient_description.empty()
                 ? fmt::format("{}  (g cycles)", grad)
                 : fmt::format("{}  (g cycles): {}", grad, o.gradient_description),
             fmt::format("{}  (g cycles)", grad), grad}),
       th.normal);
  // The session's iteration count goes on across runs; each run makes up to max_iterations.
  if (o.in_run) {
    line("iteration",
         best({fmt::format("{} of {} in this run, {} in all", o.run_iteration, o.max_iterations,
                           o.iteration),
               fmt::format("{} of {} this run, {} all", o.run_iteration, o.max_iterations,
                           o.iteration),
               fmt::format("{}/{} run, {} all", o.run_iteration, o.max_iterations, o.iteration),
               std::to_string(o.iteration)}),
         th.normal);
  } else {
    line("iteration",
         best({fmt::format("{} in all (up to {} per run)", o.iteration, o.max_iterations),
               fmt::format("{} (max {}/run)", o.iteration, o.max_iterations),
               std::to_string(o.iteration)}),
         th.normal);
  }
  line("counts",
       best({fmt::format("{} evaluations   {} gradients", o.function_evaluations,
                         o.gradient_evaluations),
             fmt::format("{} evals  {} grads", o.function_evaluations, o.gradient_evaluations),
             fmt::format("{} ev  {} gr", o.function_evaluations, o.gradient_evaluations)}),
       th.normal);
  if (y < H) {
    v.Text(0, y, PadRight("objective", lw), th.label);
    if (o.objective_history.empty()) {
      v.Text(lw, y, best({"no iterations yet", "none yet"}), th.dim, room);
    } else {
      const std::string last = fmt::format(" {}", FormatValue(o.objective_history.back()));
      const int sw = std::max(0, W - lw - TextWidth(last));
      Sparkline(v, lw, y, sw, o.objective_history, gl, th.busy);
      v.Text(lw + std::min(sw, static_cast<int>(o.objective_history.size())), y, last, th.normal);
    }
    ++y;
  }
  const bool keys_row = true;
  if (y < H) {
    v.Text(0, y, PadRight("status", lw), th.label);
    // The status may be long: wrapped over the rows left (one stays for the keys).
    std::vector<std::string> lines = WrapWords(Disp(o.status, uni), std::max(1, room));
    const int rows = std::max(1, H - y - (keys_row ? 1 : 0));
    if (static_cast<int>(lines.size()) > rows) {
      lines.resize(static_cast<std::size_t>(rows));
      std::string& tail = lines.back();
      const std::string ended = FitWords(tail + " …", room, "… (l log)");
      tail = ended.empty() ? FitWords(tail, room) : ended;
    }
    for (const std::string& l : lines) {
      if (y >= H) break;
      v.Text(lw, y, l, o.available ? th.normal : th.warning, room);
      ++y;
    }
  }
  if (y < H) {
    v.Text(0, y, PadRight("keys", lw), th.label);
    v.Text(lw, y,
           best({"n one iteration  r run/pause  x stop", "n step  r run/pause  x stop",
                 "n step  r run  x stop", "n r x"}),
           th.dim, room);
  }
}

}  // namespace rotorhq::ui
