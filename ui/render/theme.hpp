#pragma once
/// \file
/// The workbench's styles by role, and its glyphs, for colour and monochrome / UTF-8 and ASCII
/// terminals. Everything a colour says is also said by a symbol or an attribute, so a NO_COLOR
/// terminal loses nothing.

#include "ui/render/cell_buffer.hpp"
#include "ui/render/snapshot.hpp"

namespace rotorhq::ui {

struct Theme {
  Style normal, dim, label, title, border, header, header_key, selected, selected_dim;
  Style violated, active, satisfied, unknown;
  Style level[4];      ///< text style of "Level n" (index 0 = unknown)
  Color region_bg[4];  ///< chart region backgrounds by level (kDefault when not shaded)
  Color boundary1, boundary2, trail, perpendicular, axis_color;
  Color boundary1_shifted;  ///< the Level 1 boundary moved by the design margin (dashed)
  Style point, foot, tick, axis_name, provisional, history, out_of_date, modified;
  Style info, warning, error, busy, key, prompt, overlay_box;
  Color series_primary[3];
  Color series_overlay;
};

/// The theme for a terminal with or without colours.
const Theme& ThemeFor(bool color);

/// Glyphs for a UTF-8 or an ASCII terminal.
struct Glyphs {
  char32_t h, v, tl, tr, bl, br, tee_down, tee_up, tee_left, tee_right;  ///< box drawing
  char32_t tick_left;                             ///< ┤ : a y tick on the axis
  char32_t tick_down;                             ///< ┬ : an x tick on the axis
  char32_t violated, active, satisfied, unknown;  ///< constraint state symbols
  char32_t point, foot, trail, selected, history;
  char32_t gauge_fill, gauge_mark, gauge_left, gauge_right;
  char32_t spark[8];
  char32_t ellipsis;
  char32_t up, down, right, left;
};
const Glyphs& GlyphsFor(bool unicode);

inline char32_t StateGlyph(const Glyphs& g, ConstraintState s) {
  switch (s) {
    case ConstraintState::kViolated:
      return g.violated;
    case ConstraintState::kActive:
      return g.active;
    case ConstraintState::kSatisfied:
      return g.satisfied;
    default:
      return g.unknown;
  }
}

inline Style StateStyle(const Theme& t, ConstraintState s) {
  switch (s) {
    case ConstraintState::kViolated:
      return t.violated;
    case ConstraintState::kActive:
      return t.active;
    case ConstraintState::kSatisfied:
      return t.satisfied;
    default:
      return t.unknown;
  }
}

/// How a panel is framed: a full box (large layouts) or a title rule on its top row only (compact).
enum class Frame { kBox, kRule };

/// Frames the whole view as a panel titled `title`; returns the inner rectangle (local
/// coordinates). Tags (PROVISIONAL, HISTORY, ...) are then added with FrameTag from the right end
/// of the top line.
Rect DrawFrame(CellView& view, Frame frame, std::string_view title, const Theme& theme,
               const Glyphs& glyphs, bool focused = false);
/// Puts " tag " on the top line, ending at column `right_edge` - 1, and moves right_edge left past
/// it. Start with right_edge = view.width() - 1. Skipped when it would cover the title or another
/// tag.
void FrameTag(CellView& view, std::string_view tag, Style style, int& right_edge);

/// Draws a box border around `r` in `view` with a title on its top edge (and an optional
/// right-aligned tag). Returns the inner rectangle.
Rect DrawBox(CellView& view, Rect r, std::string_view title, Style title_style, const Theme& theme,
             const Glyphs& glyphs, bool focused = false);
/// Puts a tag (e.g. "PROVISIONAL") on the right end of the top edge of the box `r`.
void BoxTag(CellView& view, Rect r, std::string_view tag, Style style, int from_right = 1);

}  // namespace rotorhq::ui
