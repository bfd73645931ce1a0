#pragma once
/// \file
/// The frame the workbench draws into: a grid of cells, each one display column wide, holding one
/// Unicode code point and its style. Rendering is a pure function into a CellBuffer; the terminal
/// layer writes the cells that changed since the last frame. Nothing here knows about ncurses.
///
/// Every glyph the workbench uses is one column wide (box drawing, Braille, Greek, a few symbols).
/// A buffer made for an ASCII terminal (unicode = false) spells text in ASCII (Text: "kβ" ->
/// "kbeta", see Ascii) and replaces single glyphs (Set: Braille -> ' . : etc., see AsciiFallback),
/// so an ASCII frame never contains a byte above 0x7f. Callers that pad text to columns measure
/// Disp(text) (format.hpp).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "ui/render/geometry.hpp"

namespace rotorhq::ui {

/// Terminal colours by name. The first 16 are the ANSI colours; the tints are dark backgrounds that
/// need a 256-colour terminal and are dropped (drawn as the default background) on smaller
/// palettes.
enum class Color : std::uint8_t {
  kDefault = 0,
  kBlack,
  kRed,
  kGreen,
  kYellow,
  kBlue,
  kMagenta,
  kCyan,
  kWhite,
  kGray,
  kBrightRed,
  kBrightGreen,
  kBrightYellow,
  kBrightBlue,
  kBrightMagenta,
  kBrightCyan,
  kBrightWhite,
  kTintGreen,
  kTintYellow,
  kTintRed,
  kTintBlue,
};
inline constexpr int kNumColors = 21;

/// "default", "red", "bright-green", "tint-red", ...
std::string_view ToString(Color c);

/// Attribute bits of a cell.
enum Attr : std::uint8_t { kNone = 0, kBold = 1, kDim = 2, kReverse = 4, kUnderline = 8 };

struct Style {
  Color fg = Color::kDefault;
  Color bg = Color::kDefault;
  std::uint8_t attrs = kNone;
  bool operator==(const Style&) const = default;
  Style With(std::uint8_t more_attrs) const {
    return {fg, bg, static_cast<std::uint8_t>(attrs | more_attrs)};
  }
  Style OnBg(Color b) const { return {fg, b, attrs}; }
};

struct Cell {
  char32_t ch = U' ';
  Style style;
  bool operator==(const Cell&) const = default;
};

/// Decodes UTF-8 into code points (invalid bytes become U+FFFD, or '?' in ASCII buffers).
std::u32string DecodeUtf8(std::string_view text);
/// Encodes one code point as UTF-8.
void AppendUtf8(std::string& out, char32_t ch);
/// Number of display columns of UTF-8 text (one per code point: see the file comment).
int TextWidth(std::string_view text);
/// ASCII stand-in for a code point (itself when below 0x80).
char AsciiFallback(char32_t ch);
/// ASCII spelling of workbench text: Greek letters by name ("k_β" -> "k_beta", "Δφ" -> "Dphi"), "·"
/// ->
/// ".", "²" -> "^2", "…" -> "...", and so on; other characters by AsciiFallback. Identity on ASCII.
std::string Ascii(std::string_view text);

/// Text cut short where it was drawn: `text` in full, `shown` the part that fitted.
struct TextCut {
  std::string text;
  std::string shown;
};

/// While one is alive, every text cut short on this thread (by a width limit or the edge of its
/// view, in CellBuffer::Text, CellView::Text / TextRight / TextCentered, or by PadRight) is
/// recorded, unless only blanks were cut. The snapshot tests use it to check that no word or number
/// is cut at the supported terminal sizes. Recorders nest (the innermost records).
class TextCutRecorder {
 public:
  TextCutRecorder();
  ~TextCutRecorder();
  TextCutRecorder(const TextCutRecorder&) = delete;
  TextCutRecorder& operator=(const TextCutRecorder&) = delete;
  const std::vector<TextCut>& cuts() const { return cuts_; }
  /// Called by the drawing code; records on the innermost live recorder of this thread, if any.
  static void Report(std::u32string_view text, std::size_t shown_from, std::size_t shown_to);

 private:
  std::vector<TextCut> cuts_;
  TextCutRecorder* outer_ = nullptr;
};

/// A width x height grid of cells.
class CellBuffer {
 public:
  CellBuffer() = default;
  CellBuffer(int width, int height, bool unicode = true);

  int width() const { return width_; }
  int height() const { return height_; }
  bool unicode() const { return unicode_; }
  Rect bounds() const { return {0, 0, width_, height_}; }

  /// The cell at (x, y); precondition: inside the buffer.
  const Cell& at(int x, int y) const { return cells_[static_cast<std::size_t>(y * width_ + x)]; }
  /// Sets one cell; ignored outside the buffer. Non-ASCII code points are transliterated in ASCII
  /// buffers.
  void Set(int x, int y, char32_t ch, Style style);
  /// Changes only the style of a cell (keeps its glyph).
  void SetStyle(int x, int y, Style style);
  /// Sets the background colour of a cell (keeps glyph, foreground and attributes).
  void SetBackground(int x, int y, Color bg);
  /// Fills a rectangle (clipped) with one glyph and style.
  void Fill(Rect r, char32_t ch, Style style);
  /// Writes UTF-8 text from (x, y), clipped at the buffer's edge and at x + max_width (when >= 0).
  /// Returns the number of columns written.
  int Text(int x, int y, std::string_view text, Style style, int max_width = -1);
  /// Copies `src` with its top-left corner at (x, y), clipped.
  void Blit(const CellBuffer& src, int x, int y);

  /// The glyphs as UTF-8 lines joined by '\n' (trailing spaces kept: the grid is exact).
  std::string ToText() const;
  /// The styles as a grid of letters, one per cell, plus a legend "a: fg=green bg=default bold" of
  /// the letters in order of first appearance: the exact colour/attribute layout for snapshot
  /// tests.
  std::string ToStyleMap() const;

  bool operator==(const CellBuffer&) const = default;

 private:
  int width_ = 0;
  int height_ = 0;
  bool unicode_ = true;
  std::vector<Cell> cells_;
};

/// A clipped window onto a CellBuffer with its own origin: panels draw in local coordinates
/// (0..rect.w-1, 0..rect.h-1) and cannot touch cells outside their rectangle.
class CellView {
 public:
  CellView(CellBuffer& buffer, Rect rect);
  int width() const { return rect_.w; }
  int height() const { return rect_.h; }
  bool unicode() const { return buffer_->unicode(); }
  Rect rect() const { return rect_; }
  Rect local() const { return {0, 0, rect_.w, rect_.h}; }

  void Set(int x, int y, char32_t ch, Style style);
  void SetStyle(int x, int y, Style style);
  void SetBackground(int x, int y, Color bg);
  void Fill(Rect r, char32_t ch, Style style);
  /// As CellBuffer::Text, clipped to the view.
  int Text(int x, int y, std::string_view text, Style style, int max_width = -1);
  /// Text right-aligned so that it ends at column x_end - 1.
  int TextRight(int x_end, int y, std::string_view text, Style style);
  /// Text centred in [x, x + w).
  int TextCentered(int x, int w, int y, std::string_view text, Style style);
  const Cell* Get(int x, int y) const;
  /// A view of a sub-rectangle (local coordinates), clipped to this view.
  CellView Sub(Rect r) const;

 private:
  bool Inside(int x, int y) const { return x >= 0 && y >= 0 && x < rect_.w && y < rect_.h; }
  CellBuffer* buffer_;
  Rect rect_;
};

}  // namespace rotorhq::ui
