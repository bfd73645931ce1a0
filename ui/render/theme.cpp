#include "ui/render/theme.hpp"

namespace rotorhq::ui {
namespace {

Theme MakeColorTheme() {
  Theme t;
  t.normal = {};
  t.dim = {Color::kGray, Color::kDefault, kNone};
  t.label = {Color::kCyan, Color::kDefault, kNone};
  t.title = {Color::kBrightWhite, Color::kDefault, kBold};
  t.border = {Color::kGray, Color::kDefault, kNone};
  t.header = {Color::kBlack, Color::kCyan, kNone};
  t.header_key = {Color::kBlack, Color::kCyan, kBold};
  t.selected = {Color::kBlack, Color::kBrightCyan, kNone};
  t.selected_dim = {Color::kDefault, Color::kTintBlue, kNone};
  t.violated = {Color::kBrightRed, Color::kDefault, kBold};
  t.active = {Color::kBrightYellow, Color::kDefault, kBold};
  t.satisfied = {Color::kGreen, Color::kDefault, kNone};
  t.unknown = {Color::kGray, Color::kDefault, kNone};
  t.level[0] = t.unknown;
  t.level[1] = {Color::kBrightGreen, Color::kDefault, kBold};
  t.level[2] = {Color::kBrightYellow, Color::kDefault, kBold};
  t.level[3] = {Color::kBrightRed, Color::kDefault, kBold};
  t.region_bg[0] = Color::kDefault;
  t.region_bg[1] = Color::kTintGreen;
  t.region_bg[2] = Color::kTintYellow;
  t.region_bg[3] = Color::kTintRed;
  t.boundary1 = Color::kBrightGreen;
  t.boundary1_shifted = Color::kGreen;
  t.boundary2 = Color::kYellow;
  t.trail = Color::kCyan;
  t.perpendicular = Color::kBrightMagenta;
  t.axis_color = Color::kGray;
  t.point = {Color::kBrightWhite, Color::kDefault, kBold};
  t.foot = {Color::kBrightMagenta, Color::kDefault, kBold};
  t.tick = {Color::kGray, Color::kDefault, kNone};
  t.axis_name = {Color::kCyan, Color::kDefault, kNone};
  t.provisional = {Color::kBlack, Color::kYellow, kBold};
  t.history = {Color::kBlack, Color::kMagenta, kBold};
  t.out_of_date = {Color::kYellow, Color::kDefault, kBold};
  t.modified = {Color::kBrightYellow, Color::kCyan, kBold};
  t.info = {};
  t.warning = {Color::kBrightYellow, Color::kDefault, kBold};
  t.error = {Color::kBrightWhite, Color::kRed, kBold};
  t.busy = {Color::kBrightCyan, Color::kDefault, kBold};
  t.key = {Color::kBrightYellow, Color::kDefault, kBold};
  t.prompt = {Color::kBlack, Color::kBrightWhite, kNone};
  t.overlay_box = {Color::kDefault, Color::kDefault, kNone};
  t.series_primary[0] = Color::kBrightGreen;
  t.series_primary[1] = Color::kBrightCyan;
  t.series_primary[2] = Color::kBrightYellow;
  t.series_overlay = Color::kBrightMagenta;
  return t;
}

// Monochrome: emphasis by attributes only; the symbols and labels carry the meaning.
Theme MakeMonoTheme() {
  Theme t;
  const Style n{}, b{Color::kDefault, Color::kDefault, kBold},
      d{Color::kDefault, Color::kDefault, kDim}, r{Color::kDefault, Color::kDefault, kReverse},
      rb{Color::kDefault, Color::kDefault, kReverse | kBold};
  t.normal = n;
  t.dim = d;
  t.label = n;
  t.title = b;
  t.border = n;
  t.header = r;
  t.header_key = rb;
  t.selected = r;
  t.selected_dim = {Color::kDefault, Color::kDefault, kUnderline};
  t.violated = rb;
  t.active = b;
  t.satisfied = n;
  t.unknown = d;
  t.level[0] = d;
  t.level[1] = n;
  t.level[2] = b;
  t.level[3] = rb;
  for (auto& c : t.region_bg) c = Color::kDefault;
  t.boundary1 = t.boundary2 = t.trail = t.perpendicular = t.axis_color = Color::kDefault;
  t.boundary1_shifted = Color::kDefault;
  t.point = b;
  t.foot = b;
  t.tick = n;
  t.axis_name = n;
  t.provisional = rb;
  t.history = rb;
  t.out_of_date = b;
  t.modified = rb;
  t.info = n;
  t.warning = b;
  t.error = rb;
  t.busy = b;
  t.key = b;
  t.prompt = r;
  t.overlay_box = n;
  for (auto& c : t.series_primary) c = Color::kDefault;
  t.series_overlay = Color::kDefault;
  return t;
}

}  // namespace

const Theme& ThemeFor(bool color) {
  static const Theme c = MakeColorTheme(), m = MakeMonoTheme();
  return color ? c : m;
}

const Glyphs& GlyphsFor(bool unicode) {
  static const Glyphs u{U'─', U'│',
                        U'┌', U'┐',
                        U'└', U'┘',
                        U'┬', U'┴',
                        U'┤', U'├',
                        U'┤', U'┬',
                        U'✗', U'◆',
                        U'✓', U'?',
                        U'●', U'×',
                        U'•', U'▸',
                        U'◂', U'─',
                        U'┃', U'├',
                        U'┤', {U'▁', U'▂', U'▃', U'▄', U'▅', U'▆', U'▇', U'█'},
                        U'…', U'↑',
                        U'↓', U'→',
                        U'←'};
  static const Glyphs a{'-', '|',
                        '+', '+',
                        '+', '+',
                        '+', '+',
                        '+', '+',
                        '+', '+',
                        'X', '!',
                        '+', '?',
                        'O', 'x',
                        'o', '>',
                        '<', '-',
                        '|', '[',
                        ']', {'_', '_', '.', '-', '-', '=', '#', '#'},
                        '~', '^',
                        'v', '>',
                        '<'};
  return unicode ? u : a;
}

Rect DrawBox(CellView& view, Rect r, std::string_view title, Style title_style, const Theme& theme,
             const Glyphs& g, bool focused) {
  if (r.w < 2 || r.h < 2) return {r.x, r.y, 0, 0};
  const Style bs = focused ? theme.title : theme.border;
  for (int x = r.x + 1; x < r.right() - 1; ++x) {
    view.Set(x, r.y, g.h, bs);
    view.Set(x, r.bottom() - 1, g.h, bs);
  }
  for (int y = r.y + 1; y < r.bottom() - 1; ++y) {
    view.Set(r.x, y, g.v, bs);
    view.Set(r.right() - 1, y, g.v, bs);
  }
  view.Set(r.x, r.y, g.tl, bs);
  view.Set(r.right() - 1, r.y, g.tr, bs);
  view.Set(r.x, r.bottom() - 1, g.bl, bs);
  view.Set(r.right() - 1, r.bottom() - 1, g.br, bs);
  if (!title.empty() && r.w > 4) {
    view.Set(r.x + 1, r.y, U' ', title_style);
    const int n = view.Text(r.x + 2, r.y, title, title_style, r.w - 5);
    view.Set(r.x + 2 + n, r.y, U' ', title_style);
  }
  return r.Inset(1);
}

Rect DrawFrame(CellView& view, Frame frame, std::string_view title, const Theme& theme,
               const Glyphs& g, bool focused) {
  const Rect r = view.local();
  const Style ts = focused ? theme.title.With(kUnderline) : theme.title;
  if (frame == Frame::kBox) return DrawBox(view, r, title, ts, theme, g, focused);
  if (r.h < 1) return r;
  const Style bs = focused ? theme.title : theme.border;
  for (int x = 0; x < r.w; ++x) view.Set(x, 0, g.h, bs);
  if (!title.empty() && r.w > 4) {
    view.Set(1, 0, U' ', ts);
    const int n = view.Text(2, 0, title, ts, r.w - 4);
    view.Set(2 + n, 0, U' ', ts);
  }
  return r.DropTop(1);
}

void FrameTag(CellView& view, std::string_view tag, Style style, int& right_edge) {
  const int tw = TextWidth(tag) + 2;
  const int x = right_edge - tw;
  if (x < 1) return;
  for (int i = x; i < x + tw; ++i) {  // never cover the title or another tag
    const Cell* c = view.Get(i, 0);
    if (!c || (c->ch != U'─' && c->ch != U'-')) return;
  }
  view.Set(x, 0, U' ', style);
  view.Text(x + 1, 0, tag, style);
  view.Set(x + tw - 1, 0, U' ', style);
  right_edge = x - 1;
}

void BoxTag(CellView& view, Rect r, std::string_view tag, Style style, int from_right) {
  const int tw = TextWidth(tag) + 2;
  const int x = r.right() - from_right - tw;
  if (x <= r.x + 2) return;
  view.Set(x, r.y, U' ', style);
  view.Text(x + 1, r.y, tag, style);
  view.Set(x + tw - 1, r.y, U' ', style);
}

}  // namespace rotorhq::ui
