#pragma once
// A fixed, hand-written Snapshot for the renderer's snapshot tests: its charts, numbers and curves
// are made up here, so the golden frames depend on the drawing code only (not on the physics, the
// spec file or the design table).

#include <cmath>
#include <numbers>

#include "ui/render/snapshot.hpp"

namespace rotorhq::ui::testing {

inline hq::Chart SyntheticQuicknessChart(const std::string& id, const std::string& xname,
                                         const std::string& yname, double x_max_deg, double y_max,
                                         double cap_deg, double y_cap, bool c_grade) {
  constexpr double kRad = std::numbers::pi / 180.0;
  hq::Chart c;
  c.id = id;
  c.title = id;
  c.kind = hq::ChartKind::kQuickness;
  c.x = {xname, "rad", "deg", 180.0 / std::numbers::pi, 0.0, x_max_deg * kRad, x_max_deg * kRad};
  c.y = {yname, "1/s", "1/s", 1.0, 0.0, y_max, y_max};
  for (int i = 0; i <= 8; ++i) {
    const double xd = cap_deg + (x_max_deg - 5 - cap_deg) * i / 8.0;
    c.level1.points.push_back({xd * kRad, y_cap - 0.55 * y_cap * i / 8.0});
  }
  hq::Boundary l2;
  for (int i = 0; i <= 8; ++i) {
    const double xd = cap_deg + (x_max_deg - 5 - cap_deg) * i / 8.0;
    l2.points.push_back({xd * kRad, 0.3 * y_cap - 0.05 * y_cap * i / 8.0});
  }
  l2.provenance = c_grade ? hq::Provenance::kC : hq::Provenance::kB;
  c.level1.provenance = hq::Provenance::kB;
  c.level2 = l2;
  return c;
}

inline hq::Chart SyntheticBandwidthChart(const std::string& id, double l1_vertical,
                                         double l2_vertical) {
  hq::Chart c;
  c.id = id;
  c.title = id;
  c.kind = hq::ChartKind::kBandwidth;
  c.x = {"omega_bw", "rad/s", "rad/s", 1.0, 0.0, 5.0, 5.0};
  c.y = {"tau_p", "s", "s", 1.0, 0.0, 0.4, 0.4};
  auto curve = [](double v0, double tau_end) {
    hq::Boundary b;
    b.points.push_back({v0, 0.0});
    b.points.push_back({v0, 0.12});
    for (int i = 1; i <= 6; ++i) {
      const double tau = 0.12 + (tau_end - 0.12) * i / 6.0;
      b.points.push_back({v0 + 1.4 * std::pow((tau - 0.12) / 0.28, 1.5), tau});
    }
    b.provenance = hq::Provenance::kC;
    return b;
  };
  c.level1 = curve(l1_vertical, 0.3);
  c.level2 = curve(l2_vertical, 0.4);
  return c;
}

/// A chart view of the synthetic snapshots with the design's point (SI), its level, the foot of
/// its perpendicular and its g.
inline ChartView SyntheticChartView(hq::Chart chart, const std::string& title, hq::ChartPoint point,
                                    int level, hq::ChartPoint foot, double g) {
  ChartView v;
  v.chart = std::move(chart);
  v.short_title = title;
  v.has_point = true;
  v.point = point;
  v.level = level;
  v.has_foot = true;
  v.foot = foot;
  v.g = g;
  return v;
}

/// One constraint row of the synthetic snapshots.
inline ConstraintRow SyntheticConstraint(const char* name, const char* short_name, double g,
                                         ConstraintState st, std::optional<int> level,
                                         const char* unit, const char* grad, const char* value,
                                         const char* detail, bool enforced = true) {
  ConstraintRow c;
  c.name = name;
  c.short_name = short_name;
  c.g = g;
  c.state = st;
  c.level = level;
  c.unit = unit;
  c.gradient = grad;
  c.value_text = value;
  c.detail = detail;
  c.cls = enforced ? ConstraintClass::kHard : ConstraintClass::kCheckOnly;
  return c;
}

inline Snapshot SyntheticSnapshot() {
  constexpr double kRad = std::numbers::pi / 180.0;
  Snapshot s;
  s.session_name = "study.json";
  s.modified = true;
  auto row = [](const char* name, const char* symbol, const char* link, const char* unit,
                const char* desc, double value, double initial, double lo, double hi, double step) {
    DesignRow r;
    r.name = name;
    r.symbol = symbol;
    r.link = link;
    r.unit = unit;
    r.description = desc;
    r.value = value;
    r.initial = initial;
    r.lower = lo;
    r.upper = hi;
    r.step = step;
    return r;
  };
  s.design = {
      row("k_p", "kp", "k_p = k_φ", "rad/(rad/s)", "roll rate and attitude gain (linked)", -0.12,
          -0.10, -0.30, -0.005, 0.005),
      row("k_q", "kq", "k_q", "rad/(rad/s)", "pitch rate gain", 0.30, 0.30, 0.02, 1.0, 0.01),
      row("k_theta", "kθ", "k_θ", "rad/rad", "pitch attitude gain", 0.0, 0.30, 0.0, 1.0, 0.01),
      row("k_r", "kr", "k_r = k_ψ", "rad/(rad/s)", "yaw rate and heading gain (linked)", -0.10,
          -0.10, -0.5, -0.005, 0.005),
      row("a1", "a1", "a1 = a2", "rad/s", "roll command-model poles (linked)", 7.5, 7.0, 0.5, 15.0,
          0.1),
      row("a3", "a3", "a3 = a4", "rad/s", "pitch command-model poles (linked)", 5.0, 5.0, 0.5, 15.0,
          0.1),
      row("k_beta", "kβ", "k_β", "N·m/rad", "flap root-spring stiffness", 55900, 53900, 2.5e4,
          1.2e5, 1000),
      row("k_zeta", "kζ", "k_ζ", "N·m/rad", "lag root-spring stiffness", 114700, 114700, 6.0e4,
          2.2e5, 2000),
      row("R", "R", "R", "-", "flap-lag structural coupling", 0.9, 0.9, 0.0, 1.0, 0.02),
      row("a_r", "ar", "a_r", "rad/s", "yaw-rate command-model pole", 2.5, 2.5, 0.5, 15.0, 0.1),
  };
  s.design[6].coupled_frequency_per_rev = 1.1234;
  s.design[6].frequency_label = "flap";
  s.design[7].coupled_frequency_per_rev = 0.7012;
  s.design[7].frequency_label = "lag";
  s.selected = 6;

  ChartView roll = SyntheticChartView(
      SyntheticQuicknessChart("roll-q", "delta_phi_min", "p_pk/delta_phi_pk", 60, 3.0, 10, 2.4,
                              true),
      "Roll quickness, TA&T", {20.0 * kRad, 2.6}, 1, {22.0 * kRad, 2.05}, -0.187);
  roll.trail = {{14.0 * kRad, 1.6}, {17.0 * kRad, 2.0}, {19.0 * kRad, 2.3}};

  const ChartView pitch = SyntheticChartView(
      SyntheticQuicknessChart("pitch-q", "delta_theta_min", "q_pk/delta_theta_pk", 30, 2.0, 5, 1.6,
                              false),
      "Pitch quickness, TA&T", {12.0 * kRad, 1.2}, 2, {12.5 * kRad, 1.40}, 0.104);

  const ChartView rbw =
      SyntheticChartView(SyntheticBandwidthChart("roll-bw", 2.5, 1.5), "Roll bandwidth, TA&T",
                         {3.4, 0.10}, 1, {2.5, 0.10}, -0.18);

  ChartView pbw;
  pbw.chart = SyntheticBandwidthChart("pitch-bw", 2.0, 1.0);
  pbw.short_title = "Pitch bandwidth, TA&T";
  pbw.has_point = false;
  pbw.note = "no -180 deg phase crossing below 100 rad/s";
  s.charts = {roll, pitch, rbw, pbw};
  s.focused_chart = 0;
  s.chart_layout = ChartLayout::kGrid;

  const auto con = [](auto... args) { return SyntheticConstraint(args...); };
  using CS = ConstraintState;
  s.constraints = {
      con("roll quickness", "roll quickness", -0.187, CS::kSatisfied, 1, "-", "tf3",
          "2.60 1/s at 20.0 deg", "provisional chart"),
      con("pitch quickness", "pitch quickness", 0.104, CS::kViolated, 2, "-", "tf3",
          "1.20 1/s at 12.0 deg", ""),
      con("roll bandwidth", "roll bandwidth", -0.18, CS::kSatisfied, 1, "-", "fd",
          "3.40 rad/s, 0.100 s", "provisional chart"),
      con("pitch bandwidth", "pitch bandwidth", 1.0, CS::kViolated, std::nullopt, "-", "fd",
          "undefined", "no -180 deg phase crossing"),
      con("flap collective stability", "flap coll stab", -21.5, CS::kSatisfied, std::nullopt, "1/s",
          "fd", "-21.6 1/s", "-21.58+41.26j 1/s"),
      con("flap regressive stability", "flap regr stab", -20.8, CS::kSatisfied, std::nullopt, "1/s",
          "fd", "-20.9 1/s", "-20.89+84.24j 1/s"),
      con("flap progressive stability", "flap prog stab", -20.8, CS::kSatisfied, std::nullopt,
          "1/s", "fd", "-20.9 1/s", "-20.89+84.24j 1/s"),
      con("flap differential stability", "flap diff stab", -23.1, CS::kSatisfied, std::nullopt,
          "1/s", "fd", "-23.1 1/s", "-23.12+43.40j 1/s"),
      con("lag collective stability", "lag coll stab", -1.81, CS::kSatisfied, std::nullopt, "1/s",
          "fd", "-1.86 1/s", "-1.863+33.77j 1/s"),
      con("lag regressive stability", "lag regr stab", -0.012, CS::kActive, std::nullopt, "1/s",
          "fd", "-0.062 1/s", "-0.062+12.88j 1/s"),
      con("lag progressive stability", "lag prog stab", -0.339, CS::kSatisfied, std::nullopt, "1/s",
          "fd", "-0.389 1/s", "-0.389+76.38j 1/s"),
      con("lag differential stability", "lag diff stab", -1.39, CS::kSatisfied, std::nullopt, "1/s",
          "fd", "-1.44 1/s", "-1.436+31.44j 1/s"),
      con("closed-loop stability", "closed loop", -0.06, CS::kSatisfied, std::nullopt, "1/s", "fd",
          "-0.060 1/s", "surge (u) -0.0598 1/s"),
  };
  s.summary.evaluated = true;
  s.summary.control_effort = 18.864;
  s.summary.violation = 1.104;
  s.summary.objective = 1.104;
  s.summary.feasible = false;
  s.summary.phase = "feasibility";
  s.summary.evaluation_seconds = 0.081;

  OptimizerView& o = s.optimizer;
  o.available = true;
  o.algorithm = "slsqp";
  o.roll_gradient = "tf3";
  o.pitch_gradient = "tf3";
  o.gradient_description = "three poles, Eq. (5) simplified";
  o.iteration = 6;
  o.max_iterations = 40;
  o.function_evaluations = 19;
  o.gradient_evaluations = 7;
  o.objective_history = {3.2, 2.9, 2.1, 1.7, 1.5, 1.2, 1.104};
  o.state = "paused";
  o.status = "iteration 6 accepted; move limit 40 %; paused after one iteration (n: next, r: run).";

  TimeHistoryView& t = s.time_history;
  t.maneuver = "roll";
  t.input = "20 deg lateral attitude step";
  t.primary_label = "full nonlinear";
  t.overlay_label = "linear 34-state";
  auto channel = [](const char* name, const char* unit, double amp, double wn, double zeta,
                    double lag, double scale) {
    TimeChannel c;
    c.name = name;
    c.unit = unit;
    c.primary.label = "full nonlinear";
    Series ov;
    ov.label = "linear 34-state";
    for (int i = 0; i <= 400; ++i) {
      const double tt = i * 0.01;
      const double wd = wn * std::sqrt(1 - zeta * zeta);
      const double resp =
          1 - std::exp(-zeta * wn * tt) *
                  (std::cos(wd * tt) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * tt));
      const double rate =
          std::exp(-zeta * wn * tt) * std::sin(wd * tt) * wn / std::sqrt(1 - zeta * zeta);
      c.primary.t_s.push_back(tt);
      c.primary.y.push_back(scale * (lag > 0 ? rate : resp) * amp);
      ov.t_s.push_back(tt);
      ov.y.push_back(0.93 * scale * (lag > 0 ? rate : resp) * amp);
    }
    c.overlay = ov;
    return c;
  };
  t.channels = {channel("φ", "deg", 20.0, 3.0, 0.6, 0, 1.0),
                channel("p", "deg/s", 20.0, 3.0, 0.6, 1, 1.0),
                channel("θ1c", "deg", 1.5, 3.0, 0.6, 1, -1.0)};

  s.status.busy = true;
  s.status.activity = "evaluating k_β = 55900";
  s.status.busy_seconds = 0.04;
  s.status.out_of_date = true;
  s.status.message = "k_β nudged +1000 N·m/rad";
  s.tick = 3;
  return s;
}

/// The synthetic snapshot with `n` charts (its four repeated), titled "Chart 1" ... "Chart n".
inline Snapshot WithCharts(int n) {
  const Snapshot base = SyntheticSnapshot();
  Snapshot s = base;
  s.charts.clear();
  for (int i = 0; i < n; ++i) {
    ChartView cv = base.charts[static_cast<std::size_t>(i) % base.charts.size()];
    cv.short_title = "Chart " + std::to_string(i + 1);
    s.charts.push_back(cv);
  }
  s.chart_layout = ChartLayout::kGrid;
  return s;
}

/// The synthetic snapshot with the six charts of the every-axis problem: its four, then yaw
/// quickness and yaw bandwidth; and a constraint list of 22 rows, the criteria added to the paper's
/// set among them (heave, coupling), some reported (checked) only.
inline Snapshot SixChartSnapshot() {
  constexpr double kRad = std::numbers::pi / 180.0;
  Snapshot s = SyntheticSnapshot();
  const ChartView yq = SyntheticChartView(
      SyntheticQuicknessChart("yaw-q", "delta_psi_min", "r_pk/delta_psi_pk", 60, 2.5, 10, 2.0,
                              false),
      "Yaw quickness, all other MTEs", {30.0 * kRad, 1.1}, 2, {31.0 * kRad, 1.45}, 0.212);
  const ChartView ybw =
      SyntheticChartView(SyntheticBandwidthChart("yaw-bw", 3.5, 2.0), "Yaw bandwidth, TA&T",
                         {2.61, 0.05}, 2, {3.5, 0.05}, 0.254);
  s.charts.push_back(yq);
  s.charts.push_back(ybw);

  const auto row = SyntheticConstraint;
  using CS = ConstraintState;
  const ConstraintRow added[] = {
      row("yaw quickness", "yaw quickness", 0.212, CS::kViolated, 2, "-", "tf3",
          "1.10 1/s at 30.0 deg", "", true),
      row("yaw bandwidth", "yaw bandwidth", 0.254, CS::kViolated, 2, "-", "fd",
          "2.61 rad/s, 0.050 s", "", true),
      row("heave response", "heave response", 0.31, CS::kViolated, 2, "-", "fd",
          "T 3.4 s, τ 0.14 s", "fit r² 0.998", false),
      row("pitch due to roll coupling", "pitch/roll coupl", -0.52, CS::kSatisfied, 1, "-", "fd",
          "0.12 at 4 s", "", false),
      row("roll due to pitch coupling", "roll/pitch coupl", -0.44, CS::kSatisfied, 1, "-", "fd",
          "0.14 at 4 s", "", false),
      row("yaw attitude hold", "yaw att hold", -0.8, CS::kSatisfied, std::nullopt, "1/s", "fd",
          "-0.80 1/s", "", true),
      row("roll attitude hold", "roll att hold", -1.1, CS::kSatisfied, std::nullopt, "1/s", "fd",
          "-1.10 1/s", "", true),
      row("pitch attitude hold", "pitch att hold", -0.9, CS::kSatisfied, std::nullopt, "1/s", "fd",
          "-0.90 1/s", "", true),
      row("heave due to collective", "heave/coll", -0.2, CS::kSatisfied, std::nullopt, "1/s", "fd",
          "0.80", "", false),
  };
  s.constraints.insert(s.constraints.begin() + 4, std::begin(added), std::end(added));
  return s;
}

}  // namespace rotorhq::ui::testing
