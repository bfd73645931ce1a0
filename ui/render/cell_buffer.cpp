#include "ui/render/cell_buffer.hpp"

#include <array>
#include <cassert>

namespace rotorhq::ui {

std::string_view ToString(Color c) {
  static constexpr std::array<std::string_view, kNumColors> names = {
      "default",     "black",        "red",           "green",       "yellow",
      "blue",        "magenta",      "cyan",          "white",       "gray",
      "bright-red",  "bright-green", "bright-yellow", "bright-blue", "bright-magenta",
      "bright-cyan", "bright-white", "tint-green",    "tint-yellow", "tint-red",
      "tint-blue"};
  const auto i = static_cast<std::size_t>(c);
  return i < names.size() ? names[i] : "?";
}

std::u32string DecodeUtf8(std::string_view s) {
  std::u32string out;
  out.reserve(s.size());
  std::size_t i = 0;
  while (i < s.size()) {
    const auto b0 = static_cast<unsigned char>(s[i]);
    int len = 0;
    char32_t cp = 0;
    if (b0 < 0x80) {
      cp = b0;
      len = 1;
    } else if ((b0 & 0xE0) == 0xC0) {
      cp = b0 & 0x1F;
      len = 2;
    } else if ((b0 & 0xF0) == 0xE0) {
      cp = b0 & 0x0F;
      len = 3;
    } else if ((b0 & 0xF8) == 0xF0) {
      cp = b0 & 0x07;
      len = 4;
    } else {
      out.push_back(U'\uFFFD');
      ++i;
      continue;
    }
    if (i + static_cast<std::size_t>(len) > s.size()) {
      out.push_back(U'\uFFFD');
      break;
    }
    bool ok = true;
    for (int k = 1; k < len; ++k) {
      const auto b = static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]);
      if ((b & 0xC0) != 0x80) {
        ok = false;
        break;
      }
      cp = (cp << 6) | (b & 0x3F);
    }
    if (!ok) {
      out.push_back(U'\uFFFD');
      ++i;
      continue;
    }
    out.push_back(cp);
    i += static_cast<std::size_t>(len);
  }
  return out;
}

void AppendUtf8(std::string& out, char32_t cp) {
  if (cp < 0x80) {
    out.push_back(static_cast<char>(cp));
  } else if (cp < 0x800) {
    out.push_back(static_cast<char>(0xC0 | (cp >> 6)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else if (cp < 0x10000) {
    out.push_back(static_cast<char>(0xE0 | (cp >> 12)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else {
    out.push_back(static_cast<char>(0xF0 | (cp >> 18)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  }
}

int TextWidth(std::string_view text) {
  int n = 0;
  for (char c : text) {
    if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) ++n;
  }
  return n;
}

char AsciiFallback(char32_t ch) {
  if (ch < 0x80) return static_cast<char>(ch);
  if (ch >= 0x2800 && ch <= 0x28FF) {  // Braille: which halves of the 2x4 cell have dots
    const unsigned bits = static_cast<unsigned>(ch - 0x2800);
    const bool top = bits & (0x01 | 0x02 | 0x08 | 0x10);
    const bool bottom = bits & (0x04 | 0x20 | 0x40 | 0x80);
    return top && bottom ? ':' : top ? '\'' : bottom ? '.' : ' ';
  }
  if (ch >= 0x2500 && ch <= 0x257F) {  // box drawing
    switch (ch) {
      case U'─':
      case U'━':
      case U'┄':
      case U'┈':
      case U'╌':
      case U'═':
        return '-';
      case U'│':
      case U'┃':
      case U'┆':
      case U'┊':
      case U'╎':
      case U'║':
        return '|';
      default:
        return '+';
    }
  }
  if (ch >= 0x2581 && ch <= 0x2588) return "_.--==##"[ch - 0x2581];
  switch (ch) {
    case U'α':
      return 'a';
    case U'β':
      return 'b';
    case U'γ':
      return 'g';
    case U'δ':
      return 'd';
    case U'Δ':
      return 'D';
    case U'ζ':
      return 'z';
    case U'θ':
      return 't';
    case U'λ':
      return 'l';
    case U'μ':
      return 'u';
    case U'ν':
      return 'v';
    case U'π':
      return 'p';
    case U'σ':
      return 's';
    case U'τ':
      return 't';
    case U'φ':
      return 'f';
    case U'ψ':
      return 'y';
    case U'ω':
      return 'w';
    case U'·':
    case U'•':
    case U'…':
      return '.';
    case U'×':
      return 'x';
    case U'●':
      return 'O';
    case U'○':
      return 'o';
    case U'◆':
    case U'◇':
      return '*';
    case U'✓':
    case U'✔':
      return '+';
    case U'✗':
    case U'✘':
      return 'X';
    case U'⚠':
      return '!';
    case U'—':
    case U'–':
    case U'−':
      return '-';
    case U'±':
      return '~';
    case U'²':
      return '2';
    case U'³':
      return '3';
    case U'°':
      return 'o';
    case U'≤':
      return '<';
    case U'≥':
      return '>';
    case U'▲':
    case U'↑':
      return '^';
    case U'▼':
    case U'↓':
      return 'v';
    case U'◀':
    case U'←':
    case U'◂':
      return '<';
    case U'▶':
    case U'→':
    case U'▸':
      return '>';
    case U'⟳':
      return '*';
    default:
      return '?';
  }
}

std::string Ascii(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char32_t c : DecodeUtf8(text)) {
    const char* rep = nullptr;
    switch (c) {
      case U'α':
        rep = "alpha";
        break;
      case U'β':
        rep = "beta";
        break;
      case U'γ':
        rep = "gamma";
        break;
      case U'δ':
        rep = "delta";
        break;
      case U'Δ':
        rep = "D";
        break;
      case U'ζ':
        rep = "zeta";
        break;
      case U'θ':
        rep = "theta";
        break;
      case U'λ':
        rep = "lambda";
        break;
      case U'ν':
        rep = "nu";
        break;
      case U'π':
        rep = "pi";
        break;
      case U'σ':
        rep = "sigma";
        break;
      case U'Σ':
        rep = "sum ";
        break;
      case U'τ':
        rep = "tau";
        break;
      case U'φ':
        rep = "phi";
        break;
      case U'ψ':
        rep = "psi";
        break;
      case U'ω':
        rep = "omega";
        break;
      case U'·':
        rep = ".";
        break;
      case U'²':
        rep = "^2";
        break;
      case U'…':
        rep = "...";
        break;
      case U'—':
      case U'–':
      case U'−':
        rep = "-";
        break;
      case U'°':
        rep = " deg";
        break;
      case U'±':
        rep = "+-";
        break;
      case U'≤':
        rep = "<=";
        break;
      case U'≥':
        rep = ">=";
        break;
      case U'→':
        rep = "->";
        break;
      case U'←':
        rep = "<-";
        break;
      case U'×':
        rep = "x";
        break;
      default:
        break;
    }
    if (rep) {
      out += rep;
    } else if (c < 0x80) {
      out.push_back(static_cast<char>(c));
    } else {
      out.push_back(AsciiFallback(c));
    }
  }
  return out;
}

CellBuffer::CellBuffer(int width, int height, bool unicode)
    : width_(std::max(0, width)),
      height_(std::max(0, height)),
      unicode_(unicode),
      cells_(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_)) {}

void CellBuffer::Set(int x, int y, char32_t ch, Style style) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  if (!unicode_ && ch >= 0x80) ch = static_cast<char32_t>(AsciiFallback(ch));
  if (ch < 0x20 || ch == 0x7F) ch = U'?';  // control characters would move the terminal's cursor
  cells_[static_cast<std::size_t>(y * width_ + x)] = Cell{ch, style};
}

void CellBuffer::SetStyle(int x, int y, Style style) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  cells_[static_cast<std::size_t>(y * width_ + x)].style = style;
}

void CellBuffer::SetBackground(int x, int y, Color bg) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  cells_[static_cast<std::size_t>(y * width_ + x)].style.bg = bg;
}

void CellBuffer::Fill(Rect r, char32_t ch, Style style) {
  r = r.Intersect(bounds());
  for (int y = r.y; y < r.bottom(); ++y)
    for (int x = r.x; x < r.right(); ++x) Set(x, y, ch, style);
}

namespace {
thread_local TextCutRecorder* g_recorder = nullptr;

// Writes the code points of `text` from column x of a row `width` wide (clipped on both sides and
// at max_width) through `set`; reports a cut of anything but blanks. Returns the columns used.
template <class SetFn>
int WriteRow(int x, int width, const std::u32string& text, int max_width, SetFn set) {
  int n = 0;
  std::size_t first_shown = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if ((max_width >= 0 && n >= max_width) || x + n >= width) {
      TextCutRecorder::Report(text, first_shown, i);
      return n;
    }
    if (x + n < 0) first_shown = i + 1;
    set(x + n, text[i]);
    ++n;
  }
  if (first_shown > 0) TextCutRecorder::Report(text, first_shown, text.size());
  return n;
}
}  // namespace

TextCutRecorder::TextCutRecorder() : outer_(g_recorder) { g_recorder = this; }
TextCutRecorder::~TextCutRecorder() { g_recorder = outer_; }

void TextCutRecorder::Report(std::u32string_view text, std::size_t shown_from,
                             std::size_t shown_to) {
  if (!g_recorder) return;
  bool lost = false;
  for (std::size_t i = 0; i < text.size() && !lost; ++i)
    if ((i < shown_from || i >= shown_to) && text[i] != U' ') lost = true;
  if (!lost) return;
  TextCut cut;
  for (char32_t c : text) AppendUtf8(cut.text, c);
  for (std::size_t i = shown_from; i < shown_to && i < text.size(); ++i)
    AppendUtf8(cut.shown, text[i]);
  g_recorder->cuts_.push_back(std::move(cut));
}

int CellBuffer::Text(int x, int y, std::string_view text, Style style, int max_width) {
  if (y < 0 || y >= height_) return 0;
  return WriteRow(x, width_, DecodeUtf8(unicode_ ? std::string(text) : Ascii(text)), max_width,
                  [&](int col, char32_t ch) { Set(col, y, ch, style); });
}

void CellBuffer::Blit(const CellBuffer& src, int x, int y) {
  for (int sy = 0; sy < src.height(); ++sy)
    for (int sx = 0; sx < src.width(); ++sx) {
      const Cell& c = src.at(sx, sy);
      Set(x + sx, y + sy, c.ch, c.style);
    }
}

std::string CellBuffer::ToText() const {
  std::string out;
  out.reserve(static_cast<std::size_t>(width_ * height_ * 2));
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) AppendUtf8(out, at(x, y).ch);
    if (y + 1 < height_) out.push_back('\n');
  }
  return out;
}

std::string CellBuffer::ToStyleMap() const {
  static constexpr std::string_view kLetters =
      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  std::vector<Style> seen;
  std::string grid;
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const Style& s = at(x, y).style;
      std::size_t k = 0;
      while (k < seen.size() && !(seen[k] == s)) ++k;
      if (k == seen.size()) seen.push_back(s);
      grid.push_back(k < kLetters.size() ? kLetters[k] : '#');
    }
    grid.push_back('\n');
  }
  std::string legend;
  for (std::size_t k = 0; k < seen.size(); ++k) {
    const Style& s = seen[k];
    legend.push_back(k < kLetters.size() ? kLetters[k] : '#');
    legend += ": fg=";
    legend += ToString(s.fg);
    legend += " bg=";
    legend += ToString(s.bg);
    if (s.attrs & kBold) legend += " bold";
    if (s.attrs & kDim) legend += " dim";
    if (s.attrs & kReverse) legend += " reverse";
    if (s.attrs & kUnderline) legend += " underline";
    legend.push_back('\n');
  }
  return grid + legend;
}

CellView::CellView(CellBuffer& buffer, Rect rect)
    : buffer_(&buffer), rect_(rect.Intersect(buffer.bounds())) {}

void CellView::Set(int x, int y, char32_t ch, Style style) {
  if (Inside(x, y)) buffer_->Set(rect_.x + x, rect_.y + y, ch, style);
}

void CellView::SetStyle(int x, int y, Style style) {
  if (Inside(x, y)) buffer_->SetStyle(rect_.x + x, rect_.y + y, style);
}

void CellView::SetBackground(int x, int y, Color bg) {
  if (Inside(x, y)) buffer_->SetBackground(rect_.x + x, rect_.y + y, bg);
}

void CellView::Fill(Rect r, char32_t ch, Style style) {
  r = r.Intersect(local());
  buffer_->Fill({rect_.x + r.x, rect_.y + r.y, r.w, r.h}, ch, style);
}

int CellView::Text(int x, int y, std::string_view text, Style style, int max_width) {
  if (y < 0 || y >= rect_.h) return 0;
  return WriteRow(x, rect_.w, DecodeUtf8(unicode() ? std::string(text) : Ascii(text)), max_width,
                  [&](int col, char32_t ch) { Set(col, y, ch, style); });
}

int CellView::TextRight(int x_end, int y, std::string_view text, Style style) {
  const std::string t = unicode() ? std::string(text) : Ascii(text);
  return Text(x_end - TextWidth(t), y, t, style);
}

int CellView::TextCentered(int x, int w, int y, std::string_view text, Style style) {
  const int tw = TextWidth(unicode() ? std::string(text) : Ascii(text));
  return Text(x + std::max(0, (w - tw) / 2), y, text, style, w);
}

const Cell* CellView::Get(int x, int y) const {
  if (!Inside(x, y)) return nullptr;
  return &buffer_->at(rect_.x + x, rect_.y + y);
}

CellView CellView::Sub(Rect r) const {
  r = r.Intersect(local());
  CellView v = *this;
  v.rect_ = {rect_.x + r.x, rect_.y + r.y, r.w, r.h};
  return v;
}

}  // namespace rotorhq::ui
