// The header line, the status line and the help overlay.
#include <fmt/format.h>

#include <algorithm>

#include "ui/panels/panels.hpp"
#include "ui/render/format.hpp"
#include "ui/render/theme.hpp"

namespace rotorhq::ui {

const std::vector<KeyHelp>& KeyHelpTable() {
  static const std::vector<KeyHelp> table = {
      {"↑ ↓  k j", "select a design variable"},
      {"+ -", "nudge it by its step"},
      {"[ ]", "step ÷10 / ×10"},
      {"Enter", "type an exact value"},
      {"J K", "select a constraint"},
      {"c C", "cycle hard/soft/obj/check"},
      {"e", "switch it on / off"},
      {"M", "design margin in %"},
      {"F", "find the largest margin"},
      {"u  Ctrl-R", "undo / redo"},
      {"← →  Tab", "prev. / next chart (page)"},
      {"PgUp PgDn", "page the constraint list"},
      {"v", "one chart / all charts"},
      {"t", "charts / time history"},
      {"p", "constraints / optimizer"},
      {"m", "roll / pitch manoeuvre"},
      {"g G", "next / previous gradient"},
      {"a A", "next / prev. algorithm"},
      {"n", "one optimizer iteration"},
      {"r", "run / pause optimizer"},
      {"x", "stop the optimizer"},
      {"l", "message log"},
      {"T", "trade studies"},
      {"< >", "history: older / newer"},
      {"Enter", "history: restore entry"},
      {"Esc", "back to current / cancel"},
      {"s", "save the session"},
      {"S", "save as a new file"},
      {"o", "open a session file"},
      {"H", "write the HTML report"},
      {"Ctrl-L", "redraw the screen"},
      {"?", "this help"},
      {"q  Ctrl-C", "quit (asks if unsaved)"},
  };
  return table;
}

void DrawHeader(const Snapshot& s, CellView v) {
  const bool uni = s.display.unicode;
  const Theme& th = ThemeFor(s.display.color);
  const int W = v.width();
  v.Fill(v.local(), U' ', th.header);
  // The pieces by priority: program, session name, [modified] / [read-only], HISTORY, the
  // optimizer state, feasibility, J, phase; "? help" last. Each form is whole or absent.
  const std::string program = " rotorhq ";
  std::string name = s.session_name.empty() ? std::string("new session") : s.session_name;
  std::vector<std::pair<std::string, Style>> marks;
  if (s.read_only) marks.push_back({"[read-only]", th.modified});
  if (s.modified) marks.push_back({"[modified]", th.modified});
  if (s.history.browsing)
    marks.push_back(
        {fmt::format("HISTORY {}/{}", s.history.index + 1, s.history.count), th.history});
  const SummaryView& sm = s.summary;
  std::string objective, objective_short, feasibility, feasibility_short, phase, unmet;
  if (sm.evaluated && sm.failure.empty()) {
    objective = fmt::format("J {} deg²s", FormatValue(sm.control_effort));
    objective_short = fmt::format("J {}", FormatValue(sm.control_effort));
    feasibility =
        sm.feasible ? "feasible" : fmt::format("infeasible Σg+ {}", FormatFixed(sm.violation, 3));
    feasibility_short = sm.feasible ? "feasible" : "infeasible";
    phase = sm.phase;
    if (!sm.soft_unmet.empty()) unmet = "soft unmet: " + sm.soft_unmet;
  } else if (!sm.failure.empty()) {
    feasibility = feasibility_short = "evaluation failed";
  }
  const std::string& state = s.optimizer.state;
  auto join = [](std::initializer_list<std::string> parts) {
    std::string out;
    for (const std::string& p : parts)
      if (!p.empty()) out += "  " + p;
    return out;
  };
  const std::vector<std::string> forms = {
      join({objective, feasibility, phase.empty() ? "" : "phase " + phase, unmet,
            "optimizer " + state}),
      join({objective, feasibility, phase, unmet, "opt. " + state}),
      join({objective, feasibility, phase.empty() ? "" : "phase " + phase, "optimizer " + state}),
      join({objective, feasibility, phase, "opt. " + state}),
      join({objective, feasibility, "opt. " + state}),
      join({objective_short, feasibility, "opt. " + state}),
      join({objective_short, feasibility_short, phase, "opt. " + state}),
      join({objective_short, feasibility_short, "opt. " + state}),
      join({feasibility_short, "opt. " + state}),
      join({"opt. " + state}),
  };
  const std::string help = " ? help ";
  auto width_of = [&](const std::string& t) { return TextWidth(Disp(t, uni)); };
  int fixed = TextWidth(program) + 1 + width_of(name);
  for (const auto& [m, st] : marks) fixed += 1 + width_of(m);
  // The session name gives way last, down to "…" plus its end.
  std::size_t chosen = forms.size();
  bool with_help = true;
  for (int pass = 0; pass < 3 && chosen == forms.size(); ++pass) {
    if (pass == 1) with_help = false;
    if (pass == 2) {
      const int room = W - (fixed - width_of(name)) - width_of(forms.back());
      std::u32string n = DecodeUtf8(name);
      while (!n.empty() && static_cast<int>(n.size()) + 1 > room) n.erase(0, 1);
      name.clear();
      if (!n.empty()) {
        AppendUtf8(name, U'…');
        for (char32_t c : n) AppendUtf8(name, c);
      }
      fixed = TextWidth(program) + 1 + width_of(name);
      for (const auto& [m, st] : marks) fixed += 1 + width_of(m);
    }
    for (std::size_t i = 0; i < forms.size(); ++i) {
      if (fixed + width_of(forms[i]) + (with_help ? TextWidth(help) : 0) <= W) {
        chosen = i;
        break;
      }
    }
  }
  int x = 0;
  auto put = [&](const std::string& text, Style st) {
    const std::string t = Disp(text, uni);
    if (x + TextWidth(t) > W) return;  // a whole piece or nothing
    x += v.Text(x, 0, t, st);
  };
  put(program, th.header_key);
  put(" " + name, th.header);
  for (const auto& [m, st] : marks) {
    put(" ", th.header);
    put(m, st);
  }
  if (chosen < forms.size()) put(forms[chosen], th.header);
  if (with_help && x + TextWidth(help) <= W) v.TextRight(W, 0, help, th.header_key);
}

namespace {

// A message in the longest form that fits `w`: whole, or cut at a word with "… l log".
std::string FitMessage(const std::string& text, int w) {
  if (TextWidth(text) <= w) return text;
  std::string t = FitWords(text, w, "… (l log)");
  if (t.empty()) t = FitWords(text, w, "…");
  return t;
}

}  // namespace

void DrawStatusLine(const Snapshot& s, CellView v, bool charts_paged) {
  const bool uni = s.display.unicode;
  const Theme& th = ThemeFor(s.display.color);
  const int W = v.width();
  v.Fill(v.local(), U' ', th.normal);
  if (s.confirm.active) {
    const Style st = th.warning.With(kReverse);
    v.Fill(v.local(), U' ', st);
    // The question in full when it fits beside the choices; otherwise it is in the box above.
    const std::string q = Disp(fmt::format(" {} ", s.confirm.question), uni);
    const std::string c = Disp(fmt::format(" {}", s.confirm.choices), uni);
    int x = 0;
    if (TextWidth(q) + TextWidth(c) <= W) x = v.Text(0, 0, q, st);
    v.Text(x, 0, FitWords(c, W - x), st, W - x);
    return;
  }
  if (s.prompt.active) {
    v.Fill(v.local(), U' ', th.prompt);
    int x = v.Text(0, 0, Disp(fmt::format(" {} ", s.prompt.label), uni), th.prompt.With(kBold));
    // Show the end of long input.
    std::u32string text = DecodeUtf8(s.prompt.text);
    const int room = std::max(1, W - x - 2);
    while (static_cast<int>(text.size()) > room - 1 && !text.empty()) text.erase(0, 1);
    std::string shown;
    for (char32_t c : text) AppendUtf8(shown, c);
    x += v.Text(x, 0, shown, th.prompt);
    v.Set(x, 0, U' ', th.prompt.With(kReverse));  // the cursor
    ++x;
    const int rest = W - x - 2;
    if (!s.prompt.error.empty()) {
      std::string e = Disp(s.prompt.error, uni);
      if (TextWidth(e) > rest && !s.prompt.error_short.empty()) e = Disp(s.prompt.error_short, uni);
      v.Text(x + 2, 0, FitMessage(e, rest), th.error, rest);
    } else if (!s.prompt.hint.empty()) {
      v.Text(x + 2, 0, FitWords(Disp(s.prompt.hint, uni), rest), th.prompt.With(kDim), rest);
    }
    return;
  }
  const StatusView& st = s.status;
  // The key legend, longest first; the chart keys lead where they page the charts. Beside a
  // message only a legend with the log key.
  const std::string full = "? help  l log  q quit", paging = "← → charts  ";
  std::vector<std::string> key_forms = {full, "? help"};
  if (charts_paged) key_forms = {paging + full, paging + "? help", full, "? help"};
  auto keys_in = [&](int room, bool with_log) {
    for (const std::string& k : key_forms) {
      const std::string shown = Disp(k, uni);
      if (TextWidth(shown) <= room && (!with_log || k.find("l log") != std::string::npos))
        return shown;
    }
    return std::string();
  };
  // Pieces: the activity (or "ready"), OUT OF DATE, the message; the keys when there is room.
  std::string activity;
  if (st.busy)
    activity = Disp(fmt::format("{} {}s", st.activity, FormatFixed(st.busy_seconds, 1)), uni);
  const std::string ood = st.out_of_date ? " OUT OF DATE " : "";
  const std::string message = Disp(st.message, uni);
  int x = 0;
  int room = W;
  // The spinner and the elapsed time stay; the activity's words give way to the message.
  if (st.busy) {
    static constexpr char32_t kSpin[] = U"⠋⠙⠹⠸⠼⠴⠦⠧⠇⠏";
    static constexpr char kAsciiSpin[] = "|/-\\";
    const char32_t c = uni ? kSpin[s.tick % 10] : static_cast<char32_t>(kAsciiSpin[s.tick % 4]);
    v.Set(x++, 0, c, th.busy);
    --room;
    const int want_message = message.empty() ? 0 : std::min(TextWidth(message) + 2, room / 2);
    const int ood_w = ood.empty() ? 0 : TextWidth(ood) + 2;
    // (fmt::format, not " " + text: GCC 12 warns falsely on the latter, -Wrestrict, PR105329.)
    std::string a = fmt::format(" {}", activity);
    const int a_room = room - want_message - ood_w;
    if (TextWidth(a) > a_room) {
      // Keep the time at the end: "⠋ evaluating k_p = -0.09… 1.2s".
      const std::string secs = fmt::format(" {}s", FormatFixed(st.busy_seconds, 1));
      std::string words =
          FitWords(fmt::format(" {}", Disp(st.activity, uni)), a_room - TextWidth(secs));
      a = words + secs;
      if (TextWidth(a) > a_room) a = secs;
    }
    x += v.Text(x, 0, a, th.busy);
  } else {
    x += v.Text(x, 0, "ready", th.dim);
  }
  if (!ood.empty() && x + 2 + TextWidth(ood) <= W) {
    x += v.Text(x, 0, "  ", th.normal);
    x += v.Text(x, 0, ood, th.out_of_date.With(kReverse));
  }
  if (!message.empty()) {
    const Style ms = st.severity == Severity::kError     ? th.error
                     : st.severity == Severity::kWarning ? th.warning
                                                         : th.info;
    const int rest = W - x - 2;
    // The keys only beside the whole message.
    const std::string keys = keys_in(rest - TextWidth(message) - 2, true);
    const std::string m = FitMessage(message, rest);
    if (!m.empty()) {
      x += v.Text(x, 0, "  ", th.normal);
      x += v.Text(x, 0, m, ms);
    }
    if (!keys.empty()) v.TextRight(W, 0, keys, th.dim);
    return;
  }
  const std::string keys = keys_in(W - x - 2, false);
  if (!keys.empty()) v.TextRight(W, 0, keys, th.dim);
}

void DrawLogOverlay(const Snapshot& s, CellView v) {
  const bool uni = s.display.unicode;
  const Theme& th = ThemeFor(s.display.color);
  const Glyphs& gl = GlyphsFor(uni);
  const int W = v.width(), H = v.height();
  const Rect box{1, 1, std::max(0, W - 2), std::max(0, H - 2)};
  if (box.w < 20 || box.h < 4) return;
  v.Fill(box, U' ', th.overlay_box);
  DrawBox(v, box, "Messages", th.title, th, gl, true);
  CellView in = v.Sub(box.Inset(1));
  const int iw = in.width() - 2, ih = in.height() - 1;  // the last row says how to leave
  // Every message whole: "14:03:11  text", wrapped under its text.
  struct Row {
    std::string time;
    std::string text;
    Style style;
  };
  std::vector<Row> rows;
  for (const LogLine& l : s.log.lines) {
    const Style st = l.severity == Severity::kError     ? th.error
                     : l.severity == Severity::kWarning ? th.warning
                                                        : th.normal;
    const int tw = TextWidth(l.time) + 2;
    const std::vector<std::string> lines = WrapWords(Disp(l.text, uni), std::max(8, iw - tw));
    for (std::size_t i = 0; i < lines.size(); ++i)
      rows.push_back({i == 0 ? l.time : "", lines[i], st});
  }
  const int total = static_cast<int>(rows.size());
  const int scroll = std::clamp(s.log.scroll, 0, std::max(0, total - ih));
  const int first = std::max(0, total - ih - scroll);
  if (rows.empty()) in.Text(1, 0, "no messages yet", th.dim, iw);
  for (int r = 0; r < ih && first + r < total; ++r) {
    const Row& row = rows[static_cast<std::size_t>(first + r)];
    const int tw = 10;
    if (!row.time.empty()) in.Text(1, r, row.time, th.dim);
    in.Text(1 + tw, r, row.text, row.style, iw - tw);
  }
  const std::string help = fmt::format("{} of {} lines  ↑ ↓ PgUp PgDn Home End scroll  Esc closes",
                                       std::min(total, first + ih), total);
  in.TextCentered(0, in.width(), in.height() - 1, FitWords(Disp(help, uni), in.width()), th.dim);
}

void DrawConfirmOverlay(const Snapshot& s, CellView v) {
  const bool uni = s.display.unicode;
  const Theme& th = ThemeFor(s.display.color);
  const Glyphs& gl = GlyphsFor(uni);
  const int W = v.width(), H = v.height();
  const int bw = std::min(W - 2, 72);
  if (bw < 20) return;
  const std::vector<std::string> lines = WrapWords(Disp(s.confirm.question, uni), bw - 4);
  const std::vector<std::string> choices = WrapWords(Disp(s.confirm.choices, uni), bw - 4);
  const int bh = std::min(H - 2, static_cast<int>(lines.size() + choices.size()) + 3);
  const Rect box{(W - bw) / 2, std::max(1, (H - bh) / 2), bw, bh};
  v.Fill(box, U' ', th.overlay_box);
  DrawBox(v, box, "Question", th.warning, th, gl, true);
  CellView in = v.Sub(box.Inset(1));
  int y = 0;
  for (const std::string& l : lines)
    if (y < in.height()) in.Text(1, y++, l, th.normal);
  ++y;
  for (const std::string& l : choices)
    if (y < in.height()) in.Text(1, y++, l, th.key);
}

void DrawHelpOverlay(const Snapshot& s, CellView v) {
  const bool uni = s.display.unicode;
  const Theme& th = ThemeFor(s.display.color);
  const Glyphs& gl = GlyphsFor(uni);
  const auto& keys = KeyHelpTable();
  const int n = static_cast<int>(keys.size());
  int kw = 0, ww = 0;
  for (const auto& k : keys) {
    kw = std::max(kw, TextWidth(Disp(k.keys, uni)));
    ww = std::max(ww, TextWidth(Disp(k.what, uni)));
  }
  const int W = v.width(), H = v.height();
  // One column when it fits in height, else two.
  int cols = n + 4 <= H ? 1 : 2;
  int col_w = kw + 2 + ww;
  if (cols == 2) col_w = std::min(col_w, (W - 6) / 2);
  const int rows = (n + cols - 1) / cols;
  const int bw = std::min(W, cols * col_w + (cols - 1) * 2 + 4);
  const int bh = std::min(H, rows + 4);
  const Rect box{(W - bw) / 2, (H - bh) / 2, bw, bh};
  v.Fill(box, U' ', th.overlay_box);
  DrawBox(v, box, "Keys", th.title, th, gl, true);
  CellView in = v.Sub(box.Inset(1));
  for (int i = 0; i < n; ++i) {
    const int c = i / rows, r = i % rows;
    const int x = 1 + c * (col_w + 2);
    if (r + 1 >= in.height()) continue;
    in.Text(x, r, Disp(keys[static_cast<std::size_t>(i)].keys, uni), th.key, kw);
    in.Text(x + kw + 2, r, Disp(keys[static_cast<std::size_t>(i)].what, uni), th.normal,
            col_w - kw - 2);
  }
  in.TextCentered(0, in.width(), in.height() - 1, "any key closes this help", th.dim);
}

}  // namespace rotorhq::ui
