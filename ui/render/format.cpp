#include "ui/render/format.hpp"

#include <fmt/format.h>

#include <cmath>

#include "ui/render/cell_buffer.hpp"

namespace rotorhq::ui {
namespace {

// "1.2e+04" -> "1.2e4", "1.0e-05" -> "1e-5".
std::string TidyExponent(std::string s) {
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  std::string mant = s.substr(0, e), ex = s.substr(e + 1);
  if (mant.find('.') != std::string::npos) {
    while (!mant.empty() && mant.back() == '0') mant.pop_back();
    if (!mant.empty() && mant.back() == '.') mant.pop_back();
  }
  bool neg = false;
  std::size_t i = 0;
  if (i < ex.size() && (ex[i] == '+' || ex[i] == '-')) neg = ex[i++] == '-';
  while (i + 1 < ex.size() && ex[i] == '0') ++i;
  return mant + "e" + (neg ? "-" : "") + ex.substr(i);
}

}  // namespace

std::string FormatValue(double v, int sig) {
  if (std::isnan(v)) return "n/a";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  const double a = std::abs(v);
  if (a == 0.0) return fmt::format("{:#.{}g}", 0.0, sig);
  if (a >= 1e4 && a < 1e7) return fmt::format("{:.0f}", v);
  if (a < 1e-3 || a >= 1e7) return TidyExponent(fmt::format("{:.{}e}", v, std::max(0, sig - 1)));
  std::string s = fmt::format("{:#.{}g}", v, sig);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

std::string FormatShort(double v, int sig) {
  if (std::isnan(v)) return "n/a";
  const double a = std::abs(v);
  if (a == 0.0) return "0";
  if (a >= 1e4 || a < 1e-3) return TidyExponent(fmt::format("{:.{}e}", v, std::max(0, sig - 1)));
  std::string s = fmt::format("{:.{}g}", v, sig);
  if (s.find('e') != std::string::npos) s = TidyExponent(s);
  return s;
}

std::string FormatShortFit(double v, int width, int sig) {
  std::string s = FormatShort(v, sig);
  for (int k = sig - 1; k >= 1 && TextWidth(s) > width; --k) s = FormatShort(v, k);
  if (TextWidth(s) > width) {
    const std::string e = TidyExponent(fmt::format("{:.0e}", v));
    if (TextWidth(e) < TextWidth(s)) s = e;
  }
  return s;
}

std::string FormatSigned(double v, int sig) {
  std::string s = FormatValue(v, sig);
  if (v > 0 || (v == 0 && !std::signbit(v))) s.insert(s.begin(), '+');
  return s;
}

std::string FormatFixed(double v, int decimals) {
  if (std::isnan(v)) return "n/a";
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

std::string PadRight(const std::string& s, int w) {
  const int tw = TextWidth(s);
  if (tw == w) return s;
  if (tw < w) return s + std::string(static_cast<std::size_t>(w - tw), ' ');
  std::string out;
  const std::u32string text = DecodeUtf8(s);
  std::size_t i = 0;
  for (; i < text.size() && static_cast<int>(i) < w; ++i) AppendUtf8(out, text[i]);
  TextCutRecorder::Report(text, 0, i);
  return out;
}

std::string FitWords(const std::string& text, int w, const std::string& ellipsis) {
  if (TextWidth(text) <= w) return text;
  const std::u32string t = DecodeUtf8(text);
  // Measured as the wider of its two spellings: "…" is "..." on an ASCII terminal.
  const int room = w - std::max(TextWidth(ellipsis), TextWidth(Ascii(ellipsis)));
  std::size_t best = 0;  // end of the longest prefix of whole words that fits
  for (std::size_t i = 1; i < t.size() && static_cast<int>(i) <= room; ++i) {
    if (t[i] == U' ' && t[i - 1] != U' ') best = i;
  }
  if (best == 0) return "";
  std::string out;
  std::size_t end = best;
  // No dangling punctuation before the ellipsis ("saved;…").
  while (end > 0 && (t[end - 1] == U',' || t[end - 1] == U';' || t[end - 1] == U':')) --end;
  for (std::size_t i = 0; i < end; ++i) AppendUtf8(out, t[i]);
  return out + ellipsis;
}

std::vector<std::string> WrapWords(const std::string& text, int w) {
  std::vector<std::string> lines;
  if (w <= 0) return lines;
  const std::u32string t = DecodeUtf8(text);
  std::u32string line;
  std::size_t i = 0;
  auto flush = [&] {
    while (!line.empty() && line.back() == U' ') line.pop_back();
    std::string out;
    for (char32_t c : line) AppendUtf8(out, c);
    lines.push_back(out);
    line.clear();
  };
  while (i < t.size()) {
    std::size_t j = i;
    while (j < t.size() && t[j] != U' ') ++j;
    std::u32string word = t.substr(i, j - i);
    while (j < t.size() && t[j] == U' ') ++j;
    i = j;
    const std::size_t used = line.size();
    const std::size_t need = used == 0 ? word.size() : used + 1 + word.size();
    if (need <= static_cast<std::size_t>(w)) {
      if (used) line += U' ';
      line += word;
      continue;
    }
    if (used) flush();
    while (word.size() > static_cast<std::size_t>(w)) {
      line = word.substr(0, static_cast<std::size_t>(w));
      flush();
      word.erase(0, static_cast<std::size_t>(w));
    }
    line = word;
  }
  if (!line.empty() || lines.empty()) flush();
  return lines;
}

int TickDecimals(double step) {
  step = std::abs(step);
  if (!(step > 0) || !std::isfinite(step)) return 0;
  for (int d = 0; d < 4; ++d) {
    const double scaled = step * std::pow(10.0, d);
    if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) return d;
  }
  return 4;
}

std::string PadLeft(const std::string& s, int w) {
  const int tw = TextWidth(s);
  if (tw >= w) return PadRight(s, w);
  return std::string(static_cast<std::size_t>(w - tw), ' ') + s;
}

std::string AxisSymbol(std::string name) {
  static const std::pair<std::string_view, std::string_view> kWords[] = {
      {"delta_", "Δ"}, {"theta", "θ"}, {"phi", "φ"},  {"psi", "ψ"},
      {"omega", "ω"},  {"tau", "τ"},   {"_bw", "_BW"}};
  for (const auto& [word, symbol] : kWords) {
    for (std::size_t pos = name.find(word); pos != std::string::npos;
         pos = name.find(word, pos + symbol.size())) {
      name.replace(pos, word.size(), symbol);
    }
  }
  return name;
}

}  // namespace rotorhq::ui
