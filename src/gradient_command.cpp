// rotorhq gradient: one constraint's gradient by one method, with the cost of every component.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <memory>
#include <optional>

#include "core/design/gradient.hpp"
#include "core/optimize/optimizer.hpp"
#include "src/case.hpp"
#include "src/cli_common.hpp"
#include "src/problem_options.hpp"
#include "src/report.hpp"

namespace rotorhq::cli {

std::string ParseConstraintName(const std::string& text) {
  // Hyphens, underscores and case do not matter, on either side ("closed-loop stability",
  // closed_loop_stability and "Closed loop stability" are the same constraint).
  auto normal = [](std::string_view s) {
    std::string t;
    for (char ch : s)
      t += (ch == '-' || ch == '_')
               ? ' '
               : static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return t;
  };
  std::string t = normal(text);
  if (t == "roll") t = "roll quickness";
  if (t == "pitch") t = "pitch quickness";
  for (std::string_view id : StandardConstraintNames()) {
    if (normal(id) == t) return std::string(id);
  }
  std::string known;
  for (auto n : StandardConstraintNames()) known += (known.empty() ? "" : ", ") + std::string(n);
  throw UsageError(fmt::format("unknown constraint '{}'; known: {}.", text, known));
}

FitWeighting ParseFitWeightingOrThrow(const std::string& text) {
  if (auto w = ParseFitWeighting(text)) return *w;
  throw UsageError(
      fmt::format("unknown fit weighting '{}'; use {}.", text, FitWeightingChoices(" or ")));
}

GradientMethod ParseMethodOrThrow(const std::string& text) {
  if (auto m = ParseGradientMethod(text)) return *m;
  throw UsageError(fmt::format(
      "unknown gradient method '{}'; use exact, full, full-central, tf3, tf21, tf31, ss4, ss10 or "
      "ss14.",
      text));
}

Json FitToJson(const FitQuality& f) {
  return {{"status", std::string(ToString(f.status))},
          {"epsilon", f.epsilon},
          {"worst_magnitude_error_db", f.worst_magnitude_error_db},
          {"worst_phase_error_deg", f.worst_phase_error_deg},
          {"worst_in_band_magnitude_error_db", f.worst_in_band_magnitude_error_db},
          {"worst_in_band_phase_error_deg", f.worst_in_band_phase_error_deg},
          {"iterations", f.iterations}};
}

Json AccuracyToJson(const LowOrderAccuracy& a, const GradientOptions& go) {
  Json j;
  j["ok"] = a.ok;
  if (!a.reason.empty()) j["reason"] = a.reason;
  j["full_point"] = {{"x", a.full_point.x}, {"y", a.full_point.y}};
  j["low_order_point"] = {{"x", a.low_order_point.x}, {"y", a.low_order_point.y}};
  j["x_relative_error"] = a.x_relative_error;
  j["y_relative_error"] = a.y_relative_error;
  j["max_chart_point_relative_error"] = go.max_chart_point_relative_error;
  if (a.fit) {
    j["epsilon"] = a.fit->epsilon;
    j["worst_fit_magnitude_error_db"] = a.worst_fit_magnitude_error_db;
    j["worst_fit_phase_error_deg"] = a.worst_fit_phase_error_deg;
    j["max_fit_magnitude_error_db"] = go.max_fit_magnitude_error_db;
    j["max_fit_phase_error_deg"] = go.max_fit_phase_error_deg;
    j["fit_band_rad_s"] = {go.fit.omega_min_rad_s, go.fit.emphasis_max_rad_s};
  }
  return j;
}

Json QuicknessGradientToJson(const QuicknessGradient& g, const Design& d,
                             const GradientOptions& go) {
  Json j;
  j["method"] = std::string(ToString(g.method));
  j["method_description"] = std::string(Describe(g.method));
  j["method_detail"] = std::string(Describe(g.method));  // as the other constraints' records say
  j["constraint"] = g.constraint;
  j["ok"] = g.ok;
  if (!g.message.empty()) j["message"] = g.message;
  j["g"] = g.g;
  j["point"] = {{"x", g.point.x}, {"y", g.point.y}, {"x_unit", "rad"}, {"y_unit", "1/s"}};
  j["geometry"] = {{"dg_dx", g.geometry.dg_dx},
                   {"dg_dy", g.geometry.dg_dy},
                   {"foot_on", std::string(hq::ToString(g.geometry.element))}};
  if (g.low_order_point)
    j["low_order_point"] = {{"x", g.low_order_point->x}, {"y", g.low_order_point->y}};
  if (!g.low_order_description.empty()) j["low_order_model"] = g.low_order_description;
  if (g.low_order_failed) j["low_order_failed"] = true;
  if (g.baseline_fit) j["baseline_fit"] = FitToJson(*g.baseline_fit);
  if (g.accuracy) j["accuracy"] = AccuracyToJson(*g.accuracy, go);
  j["baseline_seconds"] = g.baseline_seconds;
  j["components"] = Json::array();
  for (const auto& c : g.components) {
    Json cj;
    cj["variable"] = std::string(DesignTable()[static_cast<std::size_t>(c.variable)].name);
    cj["value"] = c.value;
    cj["relative"] = c.value * d[c.variable];
    cj["seconds"] = c.method_seconds;
    cj["seconds_including_linearization"] = c.seconds_including_linearization();
    if (g.method != GradientMethod::kExact) cj["step"] = c.step;  // exact takes no step
    cj["dx_dX"] = c.dx;
    cj["dy_dX"] = c.dy;
    cj["ok"] = c.ok;
    if (!c.note.empty()) cj["note"] = c.note;
    if (c.fit) cj["fit"] = FitToJson(*c.fit);
    j["components"].push_back(cj);
  }
  return j;
}

namespace {

struct GradientCommandOptions {
  std::string method = "full";
  std::string constraint = "roll quickness";
  std::optional<double> relative_step;
  std::optional<std::string> fit_weighting;
  bool json = false;
  std::string session;
};

int RunGradient(const GradientCommandOptions& o, const ProblemOptions& po) {
  const GradientMethod method = ParseMethodOrThrow(o.method);
  const std::string constraint = ParseConstraintName(o.constraint);
  if (o.relative_step && !(*o.relative_step > 1e-7 && *o.relative_step <= 0.1)) {
    throw UsageError("--step must be in (1e-7, 0.1] (a fraction of |X_i|).");
  }
  const std::optional<FitWeighting> weighting =
      o.fit_weighting ? std::optional(ParseFitWeightingOrThrow(*o.fit_weighting)) : std::nullopt;
  const Case c = LoadCaseForCommand(o.session);
  const Problem p = MakeProblem(c, po);
  const Evaluation base = Evaluate(p, c.design(), EvaluateOptions::OnTheCores());
  if (!base.ok()) {
    fmt::print(stderr, "rotorhq: the baseline evaluation failed: {}\n", base.message);
    return kExitNumerical;
  }
  // The session's step, floor, fit weighting and bounds (as the optimizer would use them), flags
  // first.
  GradientOptions go = MakeGradientOptions(c.session.optimizer, c.session.bounds);
  if (o.relative_step) go.relative_step = *o.relative_step;
  if (weighting) go.fit.weighting = *weighting;
  PerturbationSet set(p, base, go);
  const std::size_t index = p.constraints.IndexOf(constraint);
  const ConstraintGradientPath path = p.constraints[index].gradient;
  if (path != ConstraintGradientPath::kQuickness) {
    std::string message;
    const double t0 = ThreadCpuSeconds();
    const double w0 = set.WorkerCpuSeconds();
    Json j;
    j["constraint"] = constraint;
    std::array<double, kNumDesignVariables> grad{};
    std::string how;  // for the text output
    const ConstraintDefinition& def = p.constraints[index];
    const LinearizationGradients* lg = nullptr;
    std::string chart_failure;  // why a quickness chart of another manoeuvre has no exact row
    bool exact_chart = false;
    if (method == GradientMethod::kExact && path != ConstraintGradientPath::kFullEvaluation)
      lg = &set.ExactLinearization();
    if (method == GradientMethod::kExact && def.kind == ConstraintKind::kQuickness)
      exact_chart = ExactQuicknessChartRow(set, def, grad, chart_failure);
    if (exact_chart) {
      j["method"] = "exact";
      how = "exact (forward sensitivities of the manoeuvre, the quickness terms at their extrema)";
      j["method_detail"] = how;
    } else if (lg && lg->ok && lg->exact[index]) {
      grad = lg->rows[index];
      j["method"] = "exact";
      j["method_detail"] = lg->method[index];
      how = lg->method[index];
    } else {
      if (lg) {
        j["fallback"] = {{"from", "exact"},
                         {"reason", lg->ok ? lg->failure[index] : lg->message}};
      } else if (!chart_failure.empty()) {
        j["fallback"] = {{"from", "exact"}, {"reason", chart_failure}};
      } else if (method == GradientMethod::kExact) {
        j["fallback"] = {{"from", "exact"},
                         {"reason", fmt::format("{} has no exact gradient: it is differenced over "
                                                "whole evaluations of the perturbed designs",
                                                constraint)}};
      }
      grad = ConstraintGradientByFiniteDifferences(set, constraint, &message);
      if (!message.empty()) {
        fmt::print(stderr, "rotorhq: {}\n", message);
        return kExitNumerical;
      }
      const bool whole = path == ConstraintGradientPath::kFullEvaluation;
      j["method"] = whole ? "evaluation differences" : "linearization differences";
      how = whole ? "finite differences of the perturbed evaluations"
                  : "finite differences of the perturbed linearizations";
      j["note"] = whole ? "this constraint is differenced over whole evaluations of the "
                          "perturbed designs (no exact gradient for it yet)"
                        : "bandwidth, stability and attitude-hold constraints are differenced "
                          "from the perturbed linearizations unless --method exact";
    }
    const double seconds = ThreadCpuSeconds() - t0 + (set.WorkerCpuSeconds() - w0);
    j["g"] = base.constraints[index].value;
    j["cpu_seconds"] = seconds;
    j["components"] = Json::array();
    for (int i = 0; i < kNumDesignVariables; ++i) {
      j["components"].push_back(
          {{"variable", std::string(DesignTable()[static_cast<std::size_t>(i)].name)},
           {"value", grad[static_cast<std::size_t>(i)]},
           {"seconds", seconds / static_cast<double>(kNumDesignVariables)}});
    }
    if (o.json) {
      fmt::print("{}\n", j.dump(2));
    } else {
      fmt::print("Gradient of {} (g = {:+.5f}) by {}\n", j["constraint"].get<std::string>(),
                 j["g"].get<double>(), how);
      if (j.contains("fallback"))
        fmt::print("  (exact not available: {})\n", j["fallback"]["reason"].get<std::string>());
      for (int i = 0; i < kNumDesignVariables; ++i) {
        fmt::print("  {:<8} {:+12.5e} per {}\n", DesignTable()[static_cast<std::size_t>(i)].name,
                   grad[static_cast<std::size_t>(i)],
                   DesignTable()[static_cast<std::size_t>(i)].unit);
      }
    }
    return kExitOk;
  }
  const QuicknessGradient g = QuicknessConstraintGradient(set, constraint, method);
  if (o.json) {
    Json j = QuicknessGradientToJson(g, c.design(), go);
    if (IsTransferFunctionFit(g.method))
      j["fit_weighting"] = std::string(ToString(go.fit.weighting));
    if (method != GradientMethod::kExact) j["relative_step"] = go.relative_step;
    j["case"] = c.label;
    fmt::print("{}\n", j.dump(2));
    return g.ok ? kExitOk : kExitNumerical;
  }
  fmt::print("Gradient of the {} constraint by {} ({}), {}{}\n", constraint, ToString(method),
             Describe(method), c.label,
             method == GradientMethod::kExact
                 ? std::string(" (no step)")
                 : fmt::format(" at {:.2g} % steps", 100 * go.relative_step));
  fmt::print(
      "  baseline g = {:+.5f}; chart point ({:.3f} deg, {:.4f} 1/s); Eq. (4) terms dg/dx = {:+.4f} "
      "1/rad, dg/dy = {:+.4f} s (foot on the {})\n",
      g.g, g.point.x * kRadToDeg, g.point.y, g.geometry.dg_dx, g.geometry.dg_dy,
      hq::ToString(g.geometry.element));
  if (g.low_order_point) {
    const bool fit = IsTransferFunctionFit(g.method);
    fmt::print("  low-order baseline point ({:.3f} deg, {:.4f} 1/s), {:.2f} ms; {}{}\n",
               g.low_order_point->x * kRadToDeg, g.low_order_point->y, g.baseline_seconds * 1e3,
               g.low_order_description,
               fit ? fmt::format("; fit weighting {}", ToString(go.fit.weighting)) : "");
  }
  if (g.accuracy) {
    const LowOrderAccuracy& a = *g.accuracy;
    fmt::print(
        "  accuracy guard {}: chart point off by {:.1f} % (Δ_min) and {:.1f} % (quickness), limit "
        "{:.0f} %{}\n",
        a.ok ? "passed" : "FAILED", 100 * a.x_relative_error, 100 * a.y_relative_error,
        100 * go.max_chart_point_relative_error,
        a.fit ? fmt::format("; fits: ε {:.3g}, worst {:.2f} dB / {:.1f} deg in {:.3g}-{:.3g} rad/s "
                            "(limits {:.3g} dB, "
                            "{:.3g} deg)",
                            a.fit->epsilon, a.worst_fit_magnitude_error_db,
                            a.worst_fit_phase_error_deg, go.fit.omega_min_rad_s,
                            go.fit.emphasis_max_rad_s, go.max_fit_magnitude_error_db,
                            go.max_fit_phase_error_deg)
              : "");
  }
  if (!g.message.empty()) fmt::print("  {}\n", g.message);
  fmt::print("\n  {:<8} {:>13} {:>12} {:>13} {:>13} {:>10} {:>10}  {}\n", "X", "dg/dX", "X dg/dX",
             "dx/dX deg", "dy/dX 1/s", "ms", "ms +lin", "note");
  double total = 0, total_lin = 0;
  for (const auto& k : g.components) {
    const auto& v = DesignTable()[static_cast<std::size_t>(k.variable)];
    fmt::print("  {:<8} {:>+13.5e} {:>+12.5f} {:>+13.5e} {:>+13.5e} {:>10.3f} {:>10.3f}  {}\n",
               v.name, k.value, k.value * c.design()[k.variable], k.dx * kRadToDeg, k.dy,
               k.method_seconds * 1e3, k.seconds_including_linearization() * 1e3,
               k.ok ? (k.fit ? fmt::format("fit eps {:.2e}", k.fit->epsilon) : "") : k.note);
    total += k.method_seconds;
    total_lin += k.seconds_including_linearization();
  }
  fmt::print(
      "\n  CPU per component: {:.3f} ms (excluding the perturbed trim + linearization), {:.3f} ms "
      "including it\n",
      1e3 * total / std::max<std::size_t>(1, g.components.size()),
      1e3 * total_lin / std::max<std::size_t>(1, g.components.size()));
  return g.ok ? kExitOk : kExitNumerical;
}

}  // namespace

void RegisterGradientCommand(CLI::App& app, Runner& selected) {
  auto o = std::make_shared<GradientCommandOptions>();
  auto po = std::make_shared<ProblemOptions>();
  auto* cmd = app.add_subcommand("gradient",
                                 "Gradient of a constraint by one method (full, full-central, tf3, "
                                 "tf21, tf31, ss4, ss10, ss14, exact)");
  cmd->add_option("--method", o->method, "gradient method")->capture_default_str();
  cmd->add_option("--constraint", o->constraint,
                  "constraint name, e.g. 'roll quickness' or pitch-quickness")
      ->capture_default_str();
  cmd->add_option("--step", o->relative_step,
                  "finite-difference step as a fraction of |X_i| (default: the session's; 0.001)");
  cmd->add_option("--fit-weighting", o->fit_weighting,
                  "Eq. (7) weighting of the tf3/tf21/tf31 fits: per-point or frequency-integral "
                  "(default: the session's; per-point)");
  cmd->add_flag("--json", o->json, "machine-readable output");
  AddProblemOptions(cmd, *po);
  AddSessionOption(cmd, o->session);
  cmd->callback([&selected, o, po] { selected = [o, po] { return RunGradient(*o, *po); }; });
}

}  // namespace rotorhq::cli
