#pragma once
/// \file
/// Number formatting for the panels: fixed significant digits that line up in columns.

#include <string>
#include <string_view>
#include <vector>

#include "ui/render/cell_buffer.hpp"

namespace rotorhq::ui {

/// `sig` significant digits with trailing zeros ("7.000", "-0.1000"); integers from 1e4 to 1e7
/// ("53900"); exponent form outside [1e-3, 1e7) ("1.2e-5"); "n/a" for NaN.
std::string FormatValue(double v, int sig = 4);
/// Short form for bounds and ticks: up to `sig` significant digits without trailing zeros, exponent
/// form ("2.5e4") from 1e4 up.
std::string FormatShort(double v, int sig = 3);
/// FormatShort with as many of `sig` significant digits as fit `width` columns (a number is
/// shortened, never cut).
std::string FormatShortFit(double v, int width, int sig = 3);
/// Like FormatValue with a leading '+' for positive values.
std::string FormatSigned(double v, int sig = 3);
/// Fixed decimals ("0.153", "-1.815").
std::string FormatFixed(double v, int decimals);
/// Pads (or cuts, by display width) UTF-8 text to exactly `w` columns, left or right aligned.
std::string PadRight(const std::string& s, int w);
std::string PadLeft(const std::string& s, int w);

/// Text that fits `w` columns, shortened at a word boundary: `text` itself when it fits, else its
/// longest prefix of whole words followed by `ellipsis` (so no word or number is ever cut), or ""
/// when not even the first word fits.
std::string FitWords(const std::string& text, int w, const std::string& ellipsis = "…");
/// `text` wrapped into lines of at most `w` columns at spaces; a word longer than a line (a long
/// path) is split over lines, nothing is lost.
std::vector<std::string> WrapWords(const std::string& text, int w);
/// Tick labels of evenly spaced ticks: as many decimals as the step needs (2.5 -> "2.5", "7.5"; 10
/// -> "10"), at most 4.
int TickDecimals(double step);

/// `text` itself on a UTF-8 terminal, Ascii(text) otherwise: use it before measuring or padding
/// text.
inline std::string Disp(std::string_view text, bool unicode) {
  return unicode ? std::string(text) : Ascii(text);
}

/// Axis quantity names of the spec files ("delta_phi_min", "p_pk/delta_phi_pk", "omega_bw",
/// "tau_p") as symbols: "Δφ_min", "p_pk/Δφ_pk", "ω_BW", "τ_p".
std::string AxisSymbol(std::string name);

}  // namespace rotorhq::ui
