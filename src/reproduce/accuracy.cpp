// The accuracy guard of the low-order gradient methods, shared by table1 and fig3.
#include <fmt/format.h>

#include "core/model/units.hpp"
#include "src/reproduce/output.hpp"
#include "src/reproduce/studies.hpp"

namespace rotorhq::cli::reproduce {
namespace {

bool IsFull(GradientMethod m) { return IsFullModelMethod(m); }

std::string GuardText(const QuicknessGradient& g) {
  if (g.ok) return "ok";
  return (g.low_order_failed ? "FAILED: " : "failed: ") + g.message;
}

}  // namespace

void PrintAccuracy(Context& ctx, const std::string& heading, const MethodGradients& grads) {
  const GradientOptions go = ctx.MakeGradientOptions();
  ctx.Print(
      "\n  {} (guard: chart point within {:.0f} % in each coordinate; fits within {:.3g} dB and "
      "{:.3g} deg over {:.3g}-{:.3g} rad/s):\n",
      heading, 100 * go.max_chart_point_relative_error, go.max_fit_magnitude_error_db,
      go.max_fit_phase_error_deg, go.fit.omega_min_rad_s, go.fit.emphasis_max_rad_s);
  ctx.Print("    {:<6} {:>9} {:>9} {:>8} {:>8} {:>9} {:>8} {:>8}  {}\n", "method", "Δmin deg",
            "Q 1/s", "Δmin err", "Q err", "fit ε", "fit dB", "fit deg", "guard");
  for (const auto& [m, g] : grads) {
    if (IsFull(m)) {
      ctx.Print("    {:<6} {:>9.3f} {:>9.4f} {:>8} {:>8} {:>9} {:>8} {:>8}  {}\n", ToString(m),
                g->point.x * kRadToDeg, g->point.y, "-", "-", "-", "-", "-",
                "the reference (full nonlinear model)");
      continue;
    }
    if (!g->accuracy) {
      ctx.Print("    {:<6} {:>9} {:>9} {:>8} {:>8} {:>9} {:>8} {:>8}  FAILED: {}\n", ToString(m),
                "-", "-", "-", "-", "-", "-", "-", g->message);
      continue;
    }
    const LowOrderAccuracy& a = *g->accuracy;
    const bool fit = a.fit.has_value();
    ctx.Print("    {:<6} {:>9.3f} {:>9.4f} {:>7.1f}% {:>7.1f}% {:>9} {:>8} {:>8}  {}\n",
              ToString(m), a.low_order_point.x * kRadToDeg, a.low_order_point.y,
              100 * a.x_relative_error, 100 * a.y_relative_error,
              fit ? fmt::format("{:.3g}", a.fit->epsilon) : "-",
              fit ? Fixed(a.worst_fit_magnitude_error_db, 2) : "-",
              fit ? Fixed(a.worst_fit_phase_error_deg, 1) : "-", GuardText(*g));
  }
}

Json AccuracyJson(const MethodGradients& grads) {
  Json rows = Json::array();
  for (const auto& [m, g] : grads) {
    if (IsFull(m)) continue;
    Json row = {{"method", std::string(ToString(m))},
                {"guard_ok", g->accuracy && g->accuracy->ok && g->ok}};
    if (!g->accuracy) {
      row["reason"] = g->message;
      rows.push_back(row);
      continue;
    }
    const LowOrderAccuracy& a = *g->accuracy;
    row["low_order_point"] = {{"x_rad", a.low_order_point.x}, {"y_per_s", a.low_order_point.y}};
    row["full_point"] = {{"x_rad", a.full_point.x}, {"y_per_s", a.full_point.y}};
    row["x_relative_error"] = JNum(a.x_relative_error);
    row["y_relative_error"] = JNum(a.y_relative_error);
    if (a.fit) {
      row["epsilon"] = JNum(a.fit->epsilon);
      row["worst_fit_magnitude_error_db"] = JNum(a.worst_fit_magnitude_error_db);
      row["worst_fit_phase_error_deg"] = JNum(a.worst_fit_phase_error_deg);
    }
    if (!g->ok) row["reason"] = g->message;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace rotorhq::cli::reproduce
