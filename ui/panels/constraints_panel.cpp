// Constraint table and the objective / feasibility summary under it. When the rows do not fit
// (compact layout), the constraints nearest to violation are kept (in their natural order) and the
// rest counted.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "ui/panels/panels.hpp"
#include "ui/render/format.hpp"
#include "ui/render/theme.hpp"

namespace rotorhq::ui {

Rect DrawDesignStateFrame(const Snapshot& s, CellView& view, Frame frame, std::string_view title,
                          int* tag_edge) {
  const Theme& th = ThemeFor(s.display.color);
  const Rect in = DrawFrame(view, frame, title, th, GlyphsFor(s.display.unicode));
  int edge = view.width() - (frame == Frame::kBox ? 2 : 1);
  if (s.history.browsing) FrameTag(view, "HISTORY", th.history, edge);
  if (s.status.out_of_date) FrameTag(view, "out of date", th.out_of_date, edge);
  if (tag_edge) *tag_edge = edge;
  return in;
}

namespace {

// The rows of a constraints panel `H` rows high: the column titles, the constraint rows (with a
// last line saying which are shown where they do not all fit), the legend of "check" when there
// is a spare row, the summary.
struct RowPlan {
  bool header = false;
  int summary_rows = 0;
  int room = 0;      ///< rows for the constraints, with the paging line where they do not all fit
  int per_page = 0;  ///< constraint rows of a page of the whole list (pages 1 on)
  int pages = 1;     ///< 1 when every row fits; else page 0 (nearest to violation) and the list's
                     ///< pages of per_page rows
  bool legend = false;
};

// Whether the optimizer works on the row's constraint (hard, soft or objective, and on).
bool Optimized(const ConstraintRow& c) { return c.on && c.cls != ConstraintClass::kCheckOnly; }

// Whether any row is a criterion reported only.
bool AnyChecked(const Snapshot& s) {
  return std::any_of(s.constraints.begin(), s.constraints.end(), [](const ConstraintRow& c) {
    return c.on && c.cls == ConstraintClass::kCheckOnly;
  });
}

// The class column: "hard", "soft", "obj", "check"; "off" for a constraint switched off.
std::string ClassText(const ConstraintRow& c) {
  if (!c.on) return "off";
  switch (c.cls) {
    case ConstraintClass::kHard:
      return "hard";
    case ConstraintClass::kSoft:
      return "soft";
    case ConstraintClass::kObjective:
      return "obj";
    case ConstraintClass::kCheckOnly:
      return "check";
  }
  return "";
}

// How the margin column reads: -g to the boundary in force alone, or (with a design margin) to
// the real Level 1 boundary and to the shifted one, long or short.
enum class MarginForm { kSingle, kBothLong, kBothShort };

RowPlan PlanRows(const Snapshot& s, int H) {
  const int n = static_cast<int>(s.constraints.size());
  RowPlan p;
  p.header = H >= 4;
  const int body = H - (p.header ? 1 : 0);
  // The summary line, which the header repeats, gives way to the last constraint row.
  p.summary_rows = H >= 6 && (body - 1 >= n || body < n) ? 1 : 0;
  p.room = body - p.summary_rows;
  p.legend = AnyChecked(s) && p.room > n;
  p.per_page = n;
  if (p.room < n && p.room >= 2) {
    p.per_page = p.room - 1;  // one line says which rows are shown
    p.pages = 1 + (n + p.per_page - 1) / p.per_page;
  }
  return p;
}

// The gradient column of a row: how its gradient is computed, or "-" for a criterion that is
// reported only or switched off (the optimizer takes no gradient of it).
std::string GradientText(const ConstraintRow& c) { return Optimized(c) ? c.gradient : "-"; }

// The first of `forms` that fits `width` (empty when none does).
std::string FirstFitting(const std::vector<std::string>& forms, int width) {
  for (const std::string& f : forms)
    if (TextWidth(f) <= width) return f;
  return {};
}

}  // namespace

int ConstraintPageCount(const Snapshot& s, Size size, Frame frame) {
  const int inner_h = size.h - (frame == Frame::kBox ? 2 : 1);
  return PlanRows(s, inner_h).pages;
}

void DrawConstraintsPanel(const Snapshot& s, CellView view, Frame frame) {
  const bool uni = s.display.unicode;
  const Theme& th = ThemeFor(s.display.color);
  const Glyphs& gl = GlyphsFor(uni);
  int tag_edge = 0;
  const Rect in = DrawDesignStateFrame(s, view, frame, "Constraints  g ≤ 0", &tag_edge);
  if (in.empty()) return;
  // The legend of "check": on the frame where it fits, else on a spare row (RowPlan).
  if (s.summary.design_margin > 0) {
    FrameTag(view, fmt::format("margin {} %", FormatShort(100 * s.summary.design_margin, 3)),
             th.label, tag_edge);
  }
  const int edge_before = tag_edge;
  if (AnyChecked(s)) FrameTag(view, "check: reported only", th.dim, tag_edge);
  const bool legend_on_frame = tag_edge != edge_before;
  CellView v = view.Sub(in);
  const int W = v.width(), H = v.height();

  const int n = static_cast<int>(s.constraints.size());
  const bool wide = W >= 56;
  const bool both = s.summary.design_margin > 0;
  // Column plan: the first of the forms below whose columns all fit whole (a value is never cut).
  // The class column is always there; then, in order of what gives way first: long names, the
  // value column, the long margins, the gradient column, the margins to both boundaries.
  auto widest = [&](auto text) {
    int w = 0;
    for (const auto& c : s.constraints) w = std::max(w, TextWidth(Disp(text(c), uni)));
    return w;
  };
  const int w_long_names = std::max(10, widest([](const ConstraintRow& c) { return c.name; }));
  const int w_short_names =
      std::max(10, widest([](const ConstraintRow& c) { return c.short_name; }));
  const int value_width = std::max(5, widest([](const ConstraintRow& c) { return c.value_text; }));
  const std::string both_long_title = "margin L1 / shifted", both_short_title = "L1 / shifted";
  const int w_both_long = std::max(TextWidth(both_long_title),
                                   widest([](const ConstraintRow& c) { return c.margins; }));
  const int w_both_short = std::max(TextWidth(both_short_title),
                                    widest([](const ConstraintRow& c) { return c.margins_short; }));
  const int w_class = 5, w_level = wide ? 5 : 2;
  // "grad", "full", "tf21"; "full*" (a fallback from a low-order method) is never cut.
  int w_grad_min = 4;
  for (const auto& c : s.constraints) {
    const std::string g = GradientText(c);
    if (g.find('*') != std::string::npos) w_grad_min = std::max(w_grad_min, TextWidth(g));
  }
  struct Columns {
    bool long_names, value;
    MarginForm margin;
    bool grad;
  };
  // With a design margin: the margins to both boundaries give way to the value column and the
  // gradient only in their short form, and go (for the single margin) last.
  const MarginForm kLong = MarginForm::kBothLong, kShort = MarginForm::kBothShort,
                   kSingle = MarginForm::kSingle;
  std::vector<Columns> forms;
  if (both && wide) {
    forms = {{true, true, kLong, true},    {false, true, kLong, true},
             {true, true, kShort, true},   {false, true, kShort, true},
             {false, false, kLong, true},  {false, false, kShort, true},
             {false, false, kShort, false}, {false, false, kSingle, true}};
  } else if (both) {
    forms = {{false, false, kShort, true}, {false, false, kShort, false},
             {false, false, kSingle, true}};
  } else if (wide) {
    forms = {{true, true, kSingle, true}, {false, true, kSingle, true},
             {false, false, kSingle, true}};
  } else {
    forms = {{false, false, kSingle, true}};
  }
  forms.push_back({false, false, kSingle, false});
  auto margin_width = [&](MarginForm mf) {
    return mf == MarginForm::kBothLong    ? w_both_long
           : mf == MarginForm::kBothShort ? w_both_short
                                          : (wide ? 8 : 7);
  };
  auto needed = [&](const Columns& f) {
    return 2 + (f.long_names ? w_long_names : w_short_names) + 1 + (f.value ? value_width + 1 : 0) +
           margin_width(f.margin) + 1 + w_level + 1 + w_class + (f.grad ? 1 + w_grad_min : 0);
  };
  Columns cols = forms.back();
  for (const Columns& f : forms) {
    if (needed(f) <= W) {
      cols = f;
      break;
    }
  }
  const bool long_names = cols.long_names;
  const int w_name = long_names ? w_long_names : w_short_names;
  const int w_value = cols.value ? value_width : 0;
  const int w_margin = margin_width(cols.margin);
  int grad_width = w_grad_min;
  for (const auto& c : s.constraints) grad_width = std::max(grad_width, TextWidth(GradientText(c)));
  const int w_grad =
      cols.grad ? std::max(w_grad_min, std::min(wide ? std::max(12, grad_width) : grad_width,
                                                W - (needed(cols) - w_grad_min)))
                : 0;
  // "full-central" where only "full-c" fits.
  auto grad_label = [&](const std::string& g) {
    const auto dash = g.find('-');
    if (TextWidth(g) <= w_grad || dash == std::string::npos) return g;
    return g.substr(0, dash + 2);
  };
  const int fixed = needed(cols) - (cols.grad ? w_grad_min - w_grad : 0);
  const bool show_detail = wide && W - fixed >= 16;

  const RowPlan plan = PlanRows(s, H);
  int y = 0;
  const int summary_rows = plan.summary_rows;
  if (plan.header) {
    ColumnTitles head{v, 2, y, th.label};
    head("constraint", w_name, false);
    if (w_value) head("value", w_value, true);
    head(cols.margin == MarginForm::kBothLong    ? both_long_title
         : cols.margin == MarginForm::kBothShort ? both_short_title
                                                 : std::string("margin"),
         w_margin, true);
    head(wide ? "level" : "L", w_level, false);
    head("class", w_class, false);
    if (w_grad) head("grad", w_grad, false);
    if (show_detail) head("detail", W - head.x, false);
    ++y;
  }

  // Which rows fit: all of them; or on page 0 the nearest to violation, on the pages after it the
  // whole list in order.
  const int page = plan.pages > 1 ? std::clamp(s.constraint_page, 0, plan.pages - 1) : 0;
  std::vector<int> shown(static_cast<std::size_t>(n));
  std::iota(shown.begin(), shown.end(), 0);
  int hidden = 0;
  if (page > 0) {
    const int first = (page - 1) * plan.per_page;
    shown.resize(static_cast<std::size_t>(std::min(n, first + plan.per_page)));
    shown.erase(shown.begin(), shown.begin() + first);
  } else if (plan.room < n && plan.room > 0) {
    const int keep = plan.room - 1;  // one line says how many are hidden
    std::vector<int> order = shown;
    // Unknown constraints first (their g is NaN), then the nearest to violation.
    auto rank = [&](int i) {
      const double g = s.constraints[static_cast<std::size_t>(i)].g;
      return std::isnan(g) ? std::numeric_limits<double>::infinity() : g;
    };
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return rank(a) > rank(b); });
    order.resize(static_cast<std::size_t>(std::max(0, keep)));
    // The selected row (J K) stays in view in place of the farthest from violation.
    const int sel = s.selected_constraint;
    if (!order.empty() && sel >= 0 && sel < n &&
        std::find(order.begin(), order.end(), sel) == order.end())
      order.back() = sel;
    std::sort(order.begin(), order.end());
    hidden = n - static_cast<int>(order.size());
    shown = order;
  }

  for (int i : shown) {
    if (y >= H - summary_rows) break;
    const ConstraintRow& c = s.constraints[static_cast<std::size_t>(i)];
    const Style st = StateStyle(th, c.state);
    // A criterion reported only, or switched off, reads dim.
    const Style text = s.status.out_of_date || !Optimized(c) ? th.dim : th.normal;
    v.Set(0, y, c.on ? StateGlyph(gl, c.state) : U' ', s.status.out_of_date ? th.dim : st);
    if (i == s.selected_constraint) v.Set(1, y, uni ? U'▸' : U'>', th.key);
    int x = 2;
    auto cell = [&](const std::string& t, int w, bool right, Style sty) {
      v.Text(x, y, right ? PadLeft(t, w) : PadRight(t, w), sty);
      x += w + 1;
    };
    cell(Disp(long_names ? c.name : c.short_name, uni), w_name, false, text);
    if (w_value) cell(Disp(c.value_text, uni), w_value, true, th.dim);
    const bool known = c.state != ConstraintState::kUnknown;
    const std::string both_text =
        cols.margin == MarginForm::kBothLong ? c.margins : c.margins_short;
    // An undefined chart point has no margin: its g = +1 is a penalty (the detail says so).
    const std::string margin_text = !known                               ? std::string()
                                    : c.undefined_point                  ? std::string("n/a")
                                    : cols.margin == MarginForm::kSingle ? FormatFixed(-c.g, 3)
                                    : both_text.empty()                  ? FormatFixed(-c.g, 3)
                                                                         : both_text;
    cell(Disp(margin_text, uni), w_margin, true, s.status.out_of_date ? th.dim : st);
    cell(c.level ? fmt::format("L{}", *c.level) : "", w_level, false,
         c.level ? th.level[std::clamp(*c.level, 0, 3)] : th.dim);
    cell(ClassText(c), w_class, false,
         !c.on || s.status.out_of_date ? th.dim
         : c.cls == ConstraintClass::kHard ? th.normal
                                           : th.label);
    if (w_grad) cell(grad_label(GradientText(c)), w_grad, false, th.dim);
    if (show_detail) cell(FitWords(Disp(c.detail, uni), W - x), W - x, false, th.dim);
    ++y;
  }
  // The paging line: what is hidden or which rows are shown, and the keys that page.
  std::vector<std::string> paging;
  if (hidden > 0) {
    int satisfied = 0;
    std::vector<bool> is_shown(static_cast<std::size_t>(n), false);
    for (int i : shown) is_shown[static_cast<std::size_t>(i)] = true;
    for (int i = 0; i < n; ++i)
      if (!is_shown[static_cast<std::size_t>(i)] &&
          s.constraints[static_cast<std::size_t>(i)].state == ConstraintState::kSatisfied)
        ++satisfied;
    const std::string more =
        fmt::format("{} more{}", hidden, satisfied == hidden ? ", all satisfied" : "");
    paging = {more + "  PgDn lists all", more + "  PgDn", more, fmt::format("{} more", hidden)};
  } else if (page > 0) {
    const int first = (page - 1) * plan.per_page + 1;
    const int last = std::min(n, first + plan.per_page - 1);
    const std::string keys = page + 1 < plan.pages ? "PgUp PgDn" : "PgUp";
    paging = {fmt::format("rows {}-{} of {}  {}", first, last, n, keys),
              fmt::format("{}-{} of {}  {}", first, last, n, keys),
              fmt::format("{}-{} of {}", first, last, n)};
  }
  if (!paging.empty() && y < H - summary_rows) {
    v.Text(2, y, FirstFitting(paging, W - 2), th.dim, W - 2);
    ++y;
  }
  if (plan.legend && !legend_on_frame && y < H - summary_rows) {
    const std::string legend =
        FirstFitting({"check  a criterion reported only, not a constraint of the optimization",
                      "check  reported only, not constrained", "check  reported only"},
                     W - 2);
    v.Text(2, y, legend, th.dim, W - 2);
    ++y;
  }

  if (summary_rows) {
    const SummaryView& sm = s.summary;
    std::string line;
    Style st = th.normal;
    if (!sm.failure.empty()) {
      line = sm.failure;
      st = th.violated;
    } else if (!sm.evaluated) {
      line = "not evaluated yet";
      st = th.dim;
    } else {
      const std::string feas = sm.feasible ? fmt::format("{} feasible", uni ? "✓" : "+")
                                           : fmt::format("{} infeasible, Σg+ {}", uni ? "✗" : "X",
                                                         FormatFixed(sm.violation, 3));
      const std::string unmet =
          sm.soft_unmet.empty() ? std::string() : fmt::format("  soft unmet: {}", sm.soft_unmet);
      const std::vector<std::string> forms = {
          fmt::format("J {} deg²s  {}  objective {}  phase {}{}", FormatValue(sm.control_effort),
                      feas, FormatValue(sm.objective), sm.phase, unmet),
          fmt::format("J {} deg²s  {}  phase {}{}", FormatValue(sm.control_effort), feas, sm.phase,
                      unmet),
          fmt::format("J {} deg²s  {}  objective {}  phase {}", FormatValue(sm.control_effort),
                      feas, FormatValue(sm.objective), sm.phase),
          fmt::format("J {} deg²s  {}  phase {}", FormatValue(sm.control_effort), feas, sm.phase),
          fmt::format("J {}  {}  {}", FormatValue(sm.control_effort), feas, sm.phase),
          fmt::format("J {}  {}", FormatValue(sm.control_effort), feas),
      };
      line = forms.back();
      for (const auto& f : forms) {
        if (TextWidth(Disp(f, uni)) <= W) {
          line = f;
          break;
        }
      }
      st = sm.feasible ? th.satisfied : th.violated;
      if (s.status.out_of_date) st = th.dim;
    }
    v.Text(0, H - 1, Disp(line, uni), st, W);
  }
}

}  // namespace rotorhq::ui
