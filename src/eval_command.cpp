// rotorhq eval: where the design stands against ADS-33 and every constraint, and its objective.
#include <fmt/format.h>

#include <memory>

#include "core/design/problem.hpp"
#include "sessions/spec_file.hpp"
#include "src/case.hpp"
#include "src/cli_common.hpp"
#include "src/problem_options.hpp"
#include "src/report.hpp"

namespace rotorhq::cli {

Json ChartToJson(const hq::Chart& chart, const ChartEvaluation& e) {
  Json j;
  j["chart"] = chart.title;
  j["x_name"] = chart.x.name;
  j["y_name"] = chart.y.name;
  j["x_unit"] = chart.x.display_unit;
  j["y_unit"] = chart.y.display_unit;
  j["provenance"] = std::string(hq::ToString(chart.provenance()));
  j["level1_provenance"] = std::string(hq::ToString(chart.level1.provenance));
  j["provisional"] = chart.provisional();
  if (!e.defined) {
    j["x"] = nullptr;
    j["y"] = nullptr;
    j["level"] = nullptr;
    j["distance"] = nullptr;
    j["foot"] = nullptr;
    j["note"] = e.note;
    return j;
  }
  const double xs = chart.x.display_per_unit, ys = chart.y.display_per_unit;
  j["x"] = e.point.x * xs;
  j["y"] = e.point.y * ys;
  j["level"] = e.level.level;
  j["distance"] = e.distance.distance;
  j["g"] = e.distance.g;
  j["foot"] = {e.distance.foot.x * xs, e.distance.foot.y * ys};
  j["foot_on"] = std::string(hq::ToString(e.distance.element));
  j["dg_dx"] = e.distance.dg_dx / xs;
  j["dg_dy"] = e.distance.dg_dy / ys;
  if (!e.note.empty()) j["note"] = e.note;
  if (!e.level.reason.empty()) j["level_note"] = e.level.reason;
  return j;
}

Json EvaluationToJson(const Problem& p, const Evaluation& ev) {
  Json j;
  j["status"] = std::string(ToString(ev.status));
  if (!ev.ok()) j["message"] = ev.message;
  // The design margin in force (a fraction of the Level 1-2 width; CONDUIT's) and the objective
  // phase's weight of the objective-class constraints.
  const double ev_margin = p.settings.constraints.design_margin;
  j["design_margin"] = ev_margin;
  j["design_margin_percent"] = 100 * ev_margin;
  j["objective_weight_deg2_s"] = p.settings.constraints.objective_weight;
  Json design = Json::object();
  for (int i = 0; i < kNumDesignVariables; ++i)
    design[std::string(DesignTable()[i].name)] = ev.design[i];
  j["design"] = design;
  Json units = Json::object();
  for (const auto& v : DesignTable()) units[std::string(v.name)] = std::string(v.unit);
  j["design_units"] = units;
  j["trim"] = TrimToJson(ev.trim);
  if (!ev.ok()) return j;
  j["frequencies"] = {{"flap_per_rev", ev.frequencies.flap_per_rev},
                      {"lag_per_rev", ev.frequencies.lag_per_rev},
                      {"flap_rad_s", ev.frequencies.flap_rad_s},
                      {"lag_rad_s", ev.frequencies.lag_rad_s}};
  j["constraints"] = Json::array();
  for (const auto& c : ev.constraints) {
    Json cj = {{"name", c.name},
               {"status", !c.on     ? "off"
                          : c.known ? "known"
                                    : "unknown"},
               {"value", c.known ? Json(c.value) : Json(nullptr)},
               {"feasible", c.on ? Json(c.feasible) : Json(nullptr)},
               {"class", std::string(ToString(c.cls))},
               {"on", c.on},
               {"detail", c.detail}};
    // g to the real Level 1 boundary, and CONDUIT's normalized g (0 on the Level 1/2 boundary, 1
    // on the Level 2/3 one) with the margin left to both boundaries in %.
    cj["boundary_value"] = c.known ? Json(c.boundary_value) : Json(nullptr);
    cj["normalized"] = c.known && c.normalized ? Json(*c.normalized) : Json(nullptr);
    if (c.known && c.normalized) {
      cj["margin_to_boundary_percent"] = -100.0 * *c.normalized;
      cj["margin_to_shifted_boundary_percent"] = -100.0 * (*c.normalized + ev_margin);
    }
    if (!c.known) cj["reason"] = c.detail;
    cj["level"] = c.level ? Json(*c.level) : Json(nullptr);
    if (!c.chart_id.empty()) cj["chart"] = c.chart_id;
    j["constraints"].push_back(cj);
  }
  // One entry per chart constraint of the problem's registry, in its order.
  j["charts"] = Json::object();
  for (const ConstraintDefinition& d : p.constraints) {
    if (!d.chart_evaluation) continue;
    const std::string id = ChartIdOf(d, p.settings.constraints);
    j["charts"][id] = ChartToJson(p.charts.Get(id), ev.*d.chart_evaluation);
  }
  auto bw = [](const hq::BandwidthResult& b) {
    auto opt = [](const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); };
    return Json{{"omega_180", opt(b.omega_180_rad_s)},
                {"omega_bw_phase", opt(b.omega_bw_phase_rad_s)},
                {"omega_bw_gain", opt(b.omega_bw_gain_rad_s)},
                {"omega_bw", opt(b.omega_bw_rad_s)},
                {"tau_p", opt(b.tau_p_s)},
                {"possibly_pio_prone", b.possibly_pio_prone},
                {"notes", b.notes}};
  };
  j["bandwidth"] = {{"roll", bw(ev.roll_bandwidth)},
                    {"pitch", bw(ev.pitch_bandwidth)},
                    {"yaw", bw(ev.yaw_bandwidth)}};
  auto qk = [](const hq::QuicknessResult& q) {
    return Json{{"delta_pk_deg", q.delta_pk_rad * kRadToDeg},
                {"delta_min_deg", q.delta_min_rad * kRadToDeg},
                {"rate_pk_deg_s", q.rate_pk_rad_s * kRadToDeg},
                {"quickness", q.quickness_per_s ? Json(*q.quickness_per_s) : Json(nullptr)},
                {"overshoot", q.overshoot}};
  };
  j["quickness"] = {{"roll", qk(ev.roll.quickness)}, {"pitch", qk(ev.pitch.quickness)}};
  if (!ev.yaw.simulation.time_s.empty()) j["quickness"]["yaw"] = qk(ev.yaw.quickness);
  const hq::ChartSet& spec = p.charts;
  if (!ev.heave_simulation.time_s.empty()) {
    const hq::HeaveFit& h = ev.heave;
    Json hj = {{"status", std::string(hq::ToString(h.status))},
               {"ok", h.ok()},
               {"message", h.message},
               {"collective_step_deg", p.settings.maneuvers.collective_step_rad * kRadToDeg},
               {"k_gain_m_s_per_rad", h.k_gain},
               {"t_hdot1_s", h.t_hdot1_s},
               {"tau_heq_s", h.tau_heq_s},
               {"r_squared", h.r_squared},
               {"rms_error_m_s", h.rms_error_m_s},
               {"fit_window_s", hq::HeaveFitOptions{}.fit_end_s}};
    if (spec.heave()) {
      const hq::HeaveLimits& l = spec.heave()->limits;
      hj["level"] = h.ok() ? Json(hq::HeaveLevel(h, l).value_or(0)) : Json(nullptr);
      hj["limits"] = {
          {"level1_t_hdot1_max_s", l.level1_t_hdot1_max_s},
          {"level1_tau_heq_max_s", l.level1_tau_heq_max_s},
          {"level2_t_hdot1_max_s",
           std::isfinite(l.level2_t_hdot1_max_s) ? Json(l.level2_t_hdot1_max_s) : Json(nullptr)},
          {"level2_tau_heq_max_s", l.level2_tau_heq_max_s},
          {"grade", std::string(hq::ToString(spec.heave()->grade))},
          {"source", spec.heave()->source}};
    }
    j["heave"] = hj;
  }
  auto coupling = [&spec](const hq::CouplingResult& c) {
    Json cj = {{"ok", c.ok()},
               {"ratio", c.ratio ? Json(*c.ratio) : Json(nullptr)},
               {"off_axis_peak_deg", c.off_axis_peak_rad * kRadToDeg},
               {"t_off_axis_peak_s", c.t_off_axis_peak_s},
               {"on_axis_change_deg", c.on_axis_change_rad * kRadToDeg},
               {"t_on_axis_s", c.t_on_axis_s},
               {"message", c.message}};
    if (spec.coupling()) {
      const hq::CouplingLimits& l = spec.coupling()->limits;
      cj["level"] = c.ok() ? Json(hq::CouplingLevel(c, l).value_or(0)) : Json(nullptr);
      cj["limits"] = {
          {"level1_max_ratio", l.level1_max_ratio},
          {"level2_max_ratio", l.level2_max_ratio ? Json(*l.level2_max_ratio) : Json(nullptr)},
          {"grade", std::string(hq::ToString(spec.coupling()->grade))},
          {"source", spec.coupling()->source}};
    }
    return cj;
  };
  j["coupling"] = {{"pitch_due_to_roll", coupling(ev.pitch_due_to_roll)},
                   {"roll_due_to_pitch", coupling(ev.roll_due_to_pitch)}};
  auto hold = [](const hq::AttitudeHoldResult& h) {
    return Json{{"type", h.holds ? "ACAH" : "attitude command, not held"},
                {"holds_attitude", h.holds},
                {"t_reach_s", h.t_reach_s ? Json(*h.t_reach_s) : Json(nullptr)},
                {"min_ratio", h.min_ratio},
                {"max_ratio", h.max_ratio},
                {"end_ratio", h.end_ratio},
                {"margin", h.margin},
                {"summary", h.summary}};
  };
  j["response_type"] = {{"roll", hold(ev.roll_hold)},
                        {"pitch", hold(ev.pitch_hold)},
                        {"yaw", {{"type", "rate command, heading hold"}}}};
  j["control_effort"] = {{"total_deg2_s", ev.control_effort},
                         {"roll_deg2_s", ev.roll.control_effort},
                         {"pitch_deg2_s", ev.pitch.control_effort}};
  j["violation"] = ev.violation;
  j["unknown_constraints"] = ev.unknown_constraints;
  j["soft_violation"] = ev.soft_violation;
  j["unknown_soft_constraints"] = ev.unknown_soft;
  j["soft_met"] = ev.soft_met();
  j["objective_terms_deg2_s"] = ev.objective_terms;
  j["phase"] = std::string(ToString(ObjectivePhaseOf(ev)));
  j["objective"] = ev.objective();
  j["objective_kind"] = !ev.feasible     ? "sum of hard constraint violations"
                        : !ev.soft_met() ? "sum of soft constraint violations"
                        : ev.objective_terms != 0.0
                            ? "control effort + weighted objective constraints (deg^2 s)"
                            : "control effort (deg^2 s)";
  j["feasible"] = ev.feasible;
  j["seconds"] = ev.seconds;
  return j;
}

namespace {

void PrintEvaluation(const Case& c, const Problem& p, const Evaluation& ev) {
  fmt::print("Evaluation of {} ({:.0f} ms)\n\n", c.label, ev.seconds * 1e3);
  fmt::print("Design                     value  unit           bounds\n");
  for (int i = 0; i < kNumDesignVariables; ++i) {
    const auto& v = DesignTable()[i];
    std::string extra;
    if (i == kFlapStiffness)
      extra = fmt::format("   flap {:.3f} /rev", ev.frequencies.flap_per_rev);
    if (i == kLagStiffness) extra = fmt::format("   lag {:.3f} /rev", ev.frequencies.lag_per_rev);
    fmt::print("  {:<12} {:>12.6g}  {:<13} [{:g}, {:g}]{}\n", std::string(v.link), ev.design[i],
               std::string(v.unit), v.lower, v.upper, extra);
  }
  const auto& t = ev.trim;
  fmt::print(
      "\nTrim: {}; theta0 {:.2f} deg, theta1c {:.2f} deg, theta1s {:.2f} deg, tail rotor {:.2f} "
      "deg, "
      "phi {:.2f} deg, theta {:.2f} deg, power {:.0f} kW\n",
      t.Summary(), t.controls.theta0 * kRadToDeg, t.controls.theta1c * kRadToDeg,
      t.controls.theta1s * kRadToDeg, t.controls.theta_tr * kRadToDeg, t.state[kPhi] * kRadToDeg,
      t.state[kTheta] * kRadToDeg, t.rotor_power_W / 1e3);
  if (!ev.ok()) {
    fmt::print("\nEvaluation stopped: {}\n", ev.message);
    return;
  }
  fmt::print(
      "\nConstraints (g <= 0 is feasible; chart distances in the chart's scaled axes, stability in "
      "1/s)\n");
  fmt::print(
      "  (class: hard, soft, objective, or check-only: shown, not optimized; design margin {:g} "
      "%{})\n",
      100 * p.settings.constraints.design_margin,
      p.settings.constraints.design_margin > 0
          ? ": g is to the Level 1 boundary the margin moved, \"to L1\" to the real one"
          : "");
  for (const auto& k : ev.constraints) {
    const std::string tag = fmt::format("{:<10}", k.on ? ToString(k.cls) : "off");
    if (!k.known) {
      fmt::print("  {} {:<28} {} g = {:>9}           {}\n", k.on ? "?" : "-", k.name, tag,
                 k.on ? "unknown" : "off", k.detail);
      continue;
    }
    std::string margin;
    if (p.settings.constraints.design_margin > 0) {
      margin = k.normalized ? fmt::format("(to L1 {:.1f} % {}) ", 100 * std::abs(*k.normalized),
                                          *k.normalized <= 0 ? "inside" : "outside")
                            : fmt::format("(to L1 g {:+.4f}) ", k.boundary_value);
    }
    fmt::print("  {} {:<28} {} g = {:+9.4f}  {}{}  {}\n", k.feasible ? " " : "!", k.name, tag,
               k.value, margin,
               k.level ? fmt::format("Level {}", *k.level) : std::string("       "), k.detail);
  }
  fmt::print("\nCharts\n");
  for (const ConstraintDefinition& d : p.constraints) {
    if (!d.chart_evaluation) continue;
    const std::string id = ChartIdOf(d, p.settings.constraints);
    const ChartEvaluation* e = &(ev.*d.chart_evaluation);
    const hq::Chart& ch = p.charts.Get(id);
    if (!e->defined) {
      fmt::print("  {:<20} undefined: {}\n", id, e->note);
      continue;
    }
    const double xs = ch.x.display_per_unit, ys = ch.y.display_per_unit;
    fmt::print(
        "  {:<20} ({:8.3f} {}, {:7.3f} {})  Level {}  D = {:.4f}, foot ({:.3f}, {:.3f}) on the {}  "
        "grade {}{}\n",
        id, e->point.x * xs, ch.x.display_unit, e->point.y * ys, ch.y.display_unit, e->level.level,
        e->distance.distance, e->distance.foot.x * xs, e->distance.foot.y * ys,
        hq::ToString(e->distance.element), hq::ToString(ch.provenance()),
        ch.provisional() ? " (PROVISIONAL)" : "");
  }
  if (ev.roll_bandwidth.possibly_pio_prone || ev.pitch_bandwidth.possibly_pio_prone) {
    fmt::print(
        "  note: gain bandwidth below phase bandwidth on an attitude-command axis (possibly "
        "PIO-prone):{}{}\n",
        ev.roll_bandwidth.possibly_pio_prone ? " roll" : "",
        ev.pitch_bandwidth.possibly_pio_prone ? " pitch" : "");
  }
  fmt::print(
      "\nQuickness: roll {:.2f} deg peak, {:.2f} deg at the first valley, {:.1f} deg/s peak rate; "
      "pitch {:.2f} deg, {:.2f} deg, {:.1f} deg/s\n",
      ev.roll.quickness.delta_pk_rad * kRadToDeg, ev.roll.quickness.delta_min_rad * kRadToDeg,
      ev.roll.quickness.rate_pk_rad_s * kRadToDeg, ev.pitch.quickness.delta_pk_rad * kRadToDeg,
      ev.pitch.quickness.delta_min_rad * kRadToDeg, ev.pitch.quickness.rate_pk_rad_s * kRadToDeg);
  if (!ev.yaw.simulation.time_s.empty()) {
    fmt::print(
        "Yaw quickness (pedal pulse {:.0f} deg/s for {:.2f} s): {:.2f} deg peak, {:.2f} deg "
        "at the first valley, {:.1f} deg/s peak rate\n",
        p.settings.maneuvers.yaw_rate_command_rad_s * kRadToDeg, p.settings.maneuvers.yaw_pulse_s,
        ev.yaw.quickness.delta_pk_rad * kRadToDeg, ev.yaw.quickness.delta_min_rad * kRadToDeg,
        ev.yaw.quickness.rate_pk_rad_s * kRadToDeg);
  }
  if (!ev.heave_simulation.time_s.empty()) {
    fmt::print("Height response (collective step {:.2f} deg, fit over 0-5 s): {}\n",
               p.settings.maneuvers.collective_step_rad * kRadToDeg, ev.heave.message);
  }
  fmt::print("Coupling: pitch due to roll: {}; roll due to pitch: {}\n",
             ev.pitch_due_to_roll.message, ev.roll_due_to_pitch.message);
  fmt::print("Response type: roll {} ({}); pitch {} ({}); yaw rate command with heading hold\n",
             ev.roll_hold.holds ? "ACAH" : "NOT ACAH", ev.roll_hold.summary,
             ev.pitch_hold.holds ? "ACAH" : "NOT ACAH", ev.pitch_hold.summary);
  if (ev.objective_terms != 0.0) {
    fmt::print(
        "Objective (objective phase): J + weight x objective-class g = {:.4f} {:+.4f} = {:.4f} "
        "deg^2 s\n",
        ev.control_effort, ev.objective_terms, ev.goal());
  }
  fmt::print("Objective: control effort J = {:.4f} deg^2 s (roll {:.4f}, pitch {:.4f}); {}\n",
             ev.control_effort, ev.roll.control_effort, ev.pitch.control_effort,
             ev.feasible
                 ? "feasible"
                 : fmt::format("INFEASIBLE, sum of violations {:.4f}{}", ev.violation,
                               ev.unknown_constraints ? fmt::format(", {} constraint(s) unknown",
                                                                    ev.unknown_constraints)
                                                      : ""));
}

}  // namespace

void RegisterEvalCommand(CLI::App& app, Runner& selected) {
  auto json = std::make_shared<bool>(false);
  auto po = std::make_shared<ProblemOptions>();
  auto session = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand(
      "eval",
      "Evaluate the design: trim, frequencies, every ADS-33 and stability constraint, objective");
  cmd->add_flag("--json", *json, "machine-readable output (keys documented in the README)");
  AddProblemOptions(cmd, *po);
  AddSessionOption(cmd, *session);
  cmd->callback([&selected, json, po, session] {
    selected = [json, po, session] {
      const Case c = LoadCaseForCommand(*session);
      const Problem p = MakeProblem(c, *po);
      const Evaluation ev = Evaluate(p, c.design(), EvaluateOptions::OnTheCores());
      if (*json) {
        Json j = EvaluationToJson(p, ev);
        j["case"] = c.label;
        fmt::print("{}\n", j.dump(2));
      } else {
        PrintEvaluation(c, p, ev);
      }
      return ev.ok() ? kExitOk : kExitNumerical;
    };
  });
}

}  // namespace rotorhq::cli
