#include "core/design/constraints.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "core/design/problem.hpp"
#include "core/hq/normalize.hpp"
#include "core/model/controls.hpp"
#include "core/model/units.hpp"

namespace rotorhq {

void ConstraintSettings::Validate() const {
  auto margin = [](double v, const char* what) {
    if (!(std::isfinite(v) && std::abs(v) <= 10.0)) {
      throw std::invalid_argument(fmt::format("{} margin must be a number within +-10 1/s.", what));
    }
  };
  margin(rotor_stability_margin_per_s, "rotor stability");
  margin(closed_loop_margin_per_s, "closed-loop stability");
  if (!(design_margin >= 0.0 && design_margin <= kMaxDesignMargin)) {
    throw std::invalid_argument(fmt::format(
        "design margin must be a fraction within 0..{:g} (0 to {:g} % of the Level 1-2 width).",
        kMaxDesignMargin, 100 * kMaxDesignMargin));
  }
  if (!(std::isfinite(objective_weight) && objective_weight > 0.0 && objective_weight <= 1e6)) {
    throw std::invalid_argument(
        "objective weight must be a positive number up to 1e6 (deg^2 s per unit of g).");
  }
}

std::string_view ToString(ConstraintClass c) {
  // In the enumeration's order.
  static constexpr std::array<std::string_view, 4> kNames = {"hard", "soft", "objective",
                                                             "check-only"};
  const auto i = static_cast<std::size_t>(c);
  return i < kNames.size() ? kNames[i] : "?";
}

std::optional<ConstraintClass> ParseConstraintClass(std::string_view text) {
  for (ConstraintClass c : kConstraintClasses) {
    if (text == ToString(c)) return c;
  }
  // Version-4 sessions wrote "check"; "check only" is how the issue and the workbench say it.
  if (text == "check" || text == "check only") return ConstraintClass::kCheckOnly;
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------------
// The registry

ConstraintRegistry& ConstraintRegistry::Add(ConstraintDefinition d) {
  auto bad = [&](std::string_view why) {
    throw std::invalid_argument(fmt::format("constraint '{}': {}.", d.id, why));
  };
  if (d.id.empty()) throw std::invalid_argument("a constraint needs a non-empty id.");
  if (Find(d.id)) bad("the id is already registered");
  if (!d.evaluate) bad("no evaluation function");
  const bool chart_path = d.gradient == ConstraintGradientPath::kQuickness ||
                          d.gradient == ConstraintGradientPath::kBandwidthChart;
  if (chart_path && (d.axis != kLateral && d.axis != kLongitudinal)) {
    bad("a quickness or bandwidth gradient needs the lateral or longitudinal axis");
  }
  if (chart_path && !d.chart_evaluation)
    bad("a quickness or bandwidth gradient needs its chart point");
  if (d.chart_setting && d.chart_setting_key.empty())
    bad("a chart setting needs its key (chart_setting_key)");
  definitions_.push_back(std::move(d));
  return *this;
}

const ConstraintDefinition* ConstraintRegistry::Find(std::string_view id) const {
  for (const ConstraintDefinition& d : definitions_) {
    if (d.id == id) return &d;
  }
  return nullptr;
}

std::size_t ConstraintRegistry::IndexOf(std::string_view id) const {
  for (std::size_t i = 0; i < definitions_.size(); ++i) {
    if (definitions_[i].id == id) return i;
  }
  throw std::invalid_argument(fmt::format("no constraint '{}' in the problem.", id));
}

std::string ChartIdOf(const ConstraintDefinition& d, const ConstraintSettings& s) {
  return d.chart_setting ? s.*d.chart_setting : std::string();
}

namespace {

// A chart constraint: the point the shared stages placed on the chart named by `setting`.
ConstraintDefinition ChartDefinition(std::string_view id, ConstraintKind kind, int axis,
                                     std::string ConstraintSettings::*setting,
                                     std::string_view setting_key,
                                     ChartEvaluation Evaluation::*point,
                                     ConstraintGradientPath gradient) {
  ConstraintDefinition d;
  d.id = std::string(id);
  d.kind = kind;
  d.chart_setting = setting;
  d.chart_setting_key = setting_key;
  d.chart_evaluation = point;
  d.axis = axis;
  d.gradient = gradient;
  d.evaluate = [setting, point](const Problem& p, const Evaluation& ev) {
    return ChartConstraint(ev.*point, p.charts.Get(p.settings.constraints.*setting));
  };
  return d;
}

}  // namespace

ConstraintRegistry DefaultConstraints() {
  using CS = ConstraintSettings;
  using Path = ConstraintGradientPath;
  ConstraintRegistry r;
  r.Add(ChartDefinition(kRollQuickness, ConstraintKind::kQuickness, kLateral,
                        &CS::roll_quickness_chart, "roll_quickness_chart",
                        &Evaluation::roll_quickness, Path::kQuickness));
  r.Add(ChartDefinition(kPitchQuickness, ConstraintKind::kQuickness, kLongitudinal,
                        &CS::pitch_quickness_chart, "pitch_quickness_chart",
                        &Evaluation::pitch_quickness, Path::kQuickness));
  r.Add(ChartDefinition(kRollBandwidth, ConstraintKind::kBandwidth, kLateral,
                        &CS::roll_bandwidth_chart, "roll_bandwidth_chart",
                        &Evaluation::roll_bandwidth_chart, Path::kBandwidthChart));
  r.Add(ChartDefinition(kPitchBandwidth, ConstraintKind::kBandwidth, kLongitudinal,
                        &CS::pitch_bandwidth_chart, "pitch_bandwidth_chart",
                        &Evaluation::pitch_bandwidth_chart, Path::kBandwidthChart));
  static constexpr std::array<std::pair<RotorGroup, std::string_view>, kNumRotorGroups> kGroups = {
      {{RotorGroup::kFlapCollective, kFlapCollectiveStability},
       {RotorGroup::kFlapRegressive, kFlapRegressiveStability},
       {RotorGroup::kFlapProgressive, kFlapProgressiveStability},
       {RotorGroup::kFlapDifferential, kFlapDifferentialStability},
       {RotorGroup::kLagCollective, kLagCollectiveStability},
       {RotorGroup::kLagRegressive, kLagRegressiveStability},
       {RotorGroup::kLagProgressive, kLagProgressiveStability},
       {RotorGroup::kLagDifferential, kLagDifferentialStability}}};
  for (const auto& [group, id] : kGroups) {
    ConstraintDefinition d;
    d.id = std::string(id);
    d.kind = ConstraintKind::kRotorStability;
    d.gradient = Path::kLinearization;
    d.evaluate = [group = group](const Problem& p, const Evaluation& ev) {
      return RotorStabilityConstraint(ev.closed_loop_modes, group, p.settings.constraints);
    };
    r.Add(std::move(d));
  }
  ConstraintDefinition cl;
  cl.id = std::string(kClosedLoopStability);
  cl.kind = ConstraintKind::kClosedLoopStability;
  cl.gradient = Path::kLinearization;
  cl.evaluate = [](const Problem& p, const Evaluation& ev) {
    return ClosedLoopStabilityConstraint(ev.closed_loop_modes, p.settings.constraints);
  };
  r.Add(std::move(cl));
  for (auto [id, axis, hold] :
       {std::tuple{kRollAttitudeHold, kLateral, &Evaluation::roll_hold},
        std::tuple{kPitchAttitudeHold, kLongitudinal, &Evaluation::pitch_hold}}) {
    ConstraintDefinition d;
    d.id = std::string(id);
    d.kind = ConstraintKind::kAttitudeHold;
    d.axis = axis;
    d.gradient = Path::kLinearization;
    d.evaluate = [hold = hold](const Problem&, const Evaluation& ev) {
      return AttitudeHoldConstraint(ev.*hold);
    };
    r.Add(std::move(d));
  }
  return r;
}

namespace {

// A definition of the criteria beyond the paper's: checked only unless a problem makes it hard.
ConstraintDefinition Criterion(
    std::string_view id, ConstraintKind kind, int axis, unsigned manoeuvres,
    std::function<ConstraintValue(const Problem&, const Evaluation&)> f) {
  ConstraintDefinition d;
  d.id = std::string(id);
  d.kind = kind;
  d.axis = axis;
  d.default_class = ConstraintClass::kCheckOnly;
  d.manoeuvres = manoeuvres;
  d.evaluate = std::move(f);
  return d;
}

// The ids of a registry, kept for the life of the program.
std::vector<std::string_view> IdsOf(const ConstraintRegistry& registry) {
  std::vector<std::string_view> out;
  for (const ConstraintDefinition& d : registry) out.push_back(d.id);
  return out;
}

}  // namespace

ConstraintRegistry StandardConstraints() {
  using CS = ConstraintSettings;
  ConstraintRegistry r = DefaultConstraints();
  ConstraintDefinition yq = ChartDefinition(
      kYawQuickness, ConstraintKind::kQuickness, kPedal, &CS::yaw_quickness_chart,
      "yaw_quickness_chart", &Evaluation::yaw_quickness, ConstraintGradientPath::kFullEvaluation);
  yq.default_class = ConstraintClass::kCheckOnly;
  yq.manoeuvres = kYawPulse;
  r.Add(std::move(yq));
  // The yaw bandwidth reads only the closed-loop linearization, so a gradient differences it on
  // the perturbed linearizations (kLinearization) instead of whole evaluations.
  ConstraintDefinition yb =
      ChartDefinition(kYawBandwidth, ConstraintKind::kBandwidth, kPedal, &CS::yaw_bandwidth_chart,
                      "yaw_bandwidth_chart", &Evaluation::yaw_bandwidth_chart,
                      ConstraintGradientPath::kLinearization);
  yb.default_class = ConstraintClass::kCheckOnly;
  yb.evaluate = [](const Problem& p, const Evaluation& ev) {
    const hq::Chart& chart = p.charts.Get(p.settings.constraints.yaw_bandwidth_chart);
    // A whole evaluation has placed the point already; a gradient's perturbed linearization has
    // not (its chart id is empty), and the bandwidth is computed from it here.
    if (ev.yaw_bandwidth_chart.chart_id == chart.id)
      return ChartConstraint(ev.yaw_bandwidth_chart, chart);
    return ChartConstraint(BandwidthChartPoint(chart, YawBandwidth(ev.linearization.closed_loop)),
                           chart);
  };
  r.Add(std::move(yb));
  r.Add(Criterion(kHeaveResponse, ConstraintKind::kHeave, kCollective, kCollectiveStep,
                  [](const Problem& p, const Evaluation& ev) {
                    return HeaveConstraint(ev.heave, p.charts.heave());
                  }));
  r.Add(Criterion(kPitchDueToRoll, ConstraintKind::kCoupling, kLateral, 0,
                  [](const Problem& p, const Evaluation& ev) {
                    return CouplingConstraint(ev.pitch_due_to_roll, p.charts.coupling(), "pitch",
                                              "roll");
                  }));
  r.Add(Criterion(kRollDueToPitch, ConstraintKind::kCoupling, kLongitudinal, 0,
                  [](const Problem& p, const Evaluation& ev) {
                    return CouplingConstraint(ev.roll_due_to_pitch, p.charts.coupling(), "roll",
                                              "pitch");
                  }));
  return r;
}

const std::vector<std::string_view>& ConstraintNames() {
  static const ConstraintRegistry registry = DefaultConstraints();
  static const std::vector<std::string_view> names = IdsOf(registry);
  return names;
}

const std::vector<std::string_view>& StandardConstraintNames() {
  static const ConstraintRegistry registry = StandardConstraints();
  static const std::vector<std::string_view> names = IdsOf(registry);
  return names;
}

ConstraintClass ClassOf(const ConstraintDefinition& d, const ConstraintSettings& s) {
  const auto it = s.classes.find(d.id);
  return it == s.classes.end() ? d.default_class : it->second;
}

bool IsOn(const ConstraintDefinition& d, const ConstraintSettings& s) {
  return !s.off.contains(d.id);
}

bool IsHard(const Problem& p, const ConstraintDefinition& d) {
  return IsOn(d, p.settings.constraints) &&
         ClassOf(d, p.settings.constraints) == ConstraintClass::kHard;
}

bool IsOptimized(const Problem& p, const ConstraintDefinition& d) {
  return IsOn(d, p.settings.constraints) &&
         ClassOf(d, p.settings.constraints) != ConstraintClass::kCheckOnly;
}

std::optional<std::string> FindUnknownClass(const ConstraintRegistry& constraints,
                                            const ConstraintSettings& s) {
  for (const auto& [id, c] : s.classes) {
    if (!constraints.Find(id)) return id;
  }
  return std::nullopt;
}

std::optional<std::string> FindUnknownOff(const ConstraintRegistry& constraints,
                                          const ConstraintSettings& s) {
  for (const std::string& id : s.off) {
    if (!constraints.Find(id)) return id;
  }
  return std::nullopt;
}

const ConstraintValue* FindConstraint(const Evaluation& ev, std::string_view id) {
  for (const ConstraintValue& c : ev.constraints) {
    if (c.name == id) return &c;
  }
  return nullptr;
}

const ConstraintValue& ConstraintValueOf(const Evaluation& ev, std::string_view id) {
  if (const ConstraintValue* c = FindConstraint(ev, id)) return *c;
  throw std::invalid_argument(fmt::format("the evaluation has no value of constraint '{}'.", id));
}

// ---------------------------------------------------------------------------------------------------
// The paper's constraint functions

ConstraintValue ChartConstraint(const ChartEvaluation& e, const hq::Chart& chart) {
  ConstraintValue c;
  c.chart_id = e.chart_id;
  if (!e.defined) {
    // An undefined metric cannot be placed on the chart: reported as a violation of one chart unit
    // (a penalty, which the detail says, so that g = +1 is not read as a distance).
    c.value = 1.0;
    c.feasible = false;
    c.detail = fmt::format(
        "{}{}no point on the chart: counted as violated, g = +1 (a penalty, "
        "not a distance)",
        e.note, e.note.empty() ? "" : "; ");
    return c;
  }
  c.value = e.distance.g;
  c.feasible = c.value <= 0.0;
  c.level = e.level.level;
  // CONDUIT's normalization: the Level 1-2 width along the perpendicular is the design margin's
  // unit.
  const hq::NormalizedDistance n = hq::Normalize(chart, e.point, e.distance);
  c.normalized = n.normalized;
  c.margin_unit = n.level_width;
  const double xs = chart.x.display_per_unit, ys = chart.y.display_per_unit;
  c.detail = fmt::format("({:.3f} {}, {:.3f} {}), Level {}{}", e.point.x * xs, chart.x.display_unit,
                         e.point.y * ys, chart.y.display_unit, e.level.level,
                         chart.provisional() ? ", provisional chart" : "");
  if (!e.note.empty()) c.detail += "; " + e.note;
  c.margin_note = n.note;
  return c;
}

namespace {

std::string EigenvalueText(const Mode& m) {
  return fmt::format("{:+.4f}{:+.3f}j 1/s", m.eigenvalue.real(), m.eigenvalue.imag());
}

}  // namespace

ConstraintValue RotorStabilityConstraint(const ModeSet& modes, RotorGroup g,
                                         const ConstraintSettings& s) {
  const RotorGroupIdentification& id = modes[g];
  ConstraintValue c;
  c.name = fmt::format("{} stability", RotorGroupName(g));
  c.kind = ConstraintKind::kRotorStability;
  c.margin_unit = s.rotor_stability_margin_per_s;  // the design margin multiplies it
  if (const Mode* worst = modes.LeastStable(g)) {
    c.value = worst->eigenvalue.real() + s.rotor_stability_margin_per_s;
    const Mode& own = modes.modes[static_cast<std::size_t>(id.mode)];
    c.detail = EigenvalueText(*worst);
    if (!id.coupled_modes.empty()) {
      c.detail += worst == &own ? fmt::format(" (own mode; {} coupled mode(s) more stable)",
                                              id.coupled_modes.size())
                                : fmt::format(" (coupled mode; own mode {})", EigenvalueText(own));
    }
  } else {
    // Not identified: the constraint cannot be evaluated. Its value is only a finite best guess
    // (the least stable mode carrying any of the group's content) for records, never a result.
    c.known = false;
    const Mode* guess = nullptr;
    for (const Mode& m : modes.modes) {
      if (m.group == StateGroup::kFcs) continue;
      const bool flap = static_cast<int>(g) < static_cast<int>(RotorGroup::kLagCollective);
      const double content = m.group_participation[static_cast<std::size_t>(
          flap ? StateGroup::kFlap : StateGroup::kLag)];
      if (content >= 0.05 && (!guess || m.eigenvalue.real() > guess->eigenvalue.real())) guess = &m;
    }
    c.value = guess ? guess->eigenvalue.real() + s.rotor_stability_margin_per_s : 0.0;
    c.detail =
        fmt::format("unknown: the {} mode is not identified: {}", RotorGroupName(g), id.reason);
  }
  c.feasible = c.known && c.value <= 0.0;
  return c;
}

ConstraintValue ClosedLoopStabilityConstraint(const ModeSet& modes, const ConstraintSettings& s) {
  ConstraintValue cl;
  cl.name = std::string(kClosedLoopStability);
  cl.kind = ConstraintKind::kClosedLoopStability;
  cl.margin_unit = s.closed_loop_margin_per_s;  // the design margin multiplies it
  const Mode* worst = nullptr;
  for (const Mode& m : modes.modes) {
    if (m.rotor() || m.group == StateGroup::kFcs) continue;  // command-model poles are exact
    if (!worst || m.eigenvalue.real() > worst->eigenvalue.real()) worst = &m;
  }
  if (worst) {
    cl.value = worst->eigenvalue.real() + s.closed_loop_margin_per_s;
    cl.feasible = cl.value <= 0.0;
    cl.detail = fmt::format("least stable: {} {}", worst->name, EigenvalueText(*worst));
  } else {
    cl.known = false;
    cl.detail = modes.modes.empty() ? fmt::format("unknown: no modes ({})", modes.message)
                                    : "unknown: no airframe mode";
  }
  return cl;
}

std::vector<ConstraintValue> StabilityConstraints(const ModeSet& modes,
                                                  const ConstraintSettings& s) {
  std::vector<ConstraintValue> out;
  for (RotorGroup g : AllRotorGroups()) out.push_back(RotorStabilityConstraint(modes, g, s));
  out.push_back(ClosedLoopStabilityConstraint(modes, s));
  return out;
}

namespace {

// A criterion with limits (heave, coupling) of kind `kind` whose g is `normalized` (CONDUIT's
// normalization: the design margin's unit is 1), or, with `why` set, one that cannot be evaluated.
ConstraintValue LimitsCriterion(ConstraintKind kind, double normalized, std::string why = {}) {
  ConstraintValue c;
  c.kind = kind;
  if (!why.empty()) {
    c.known = false;
    c.detail = "unknown: " + why;
    return c;
  }
  c.value = normalized;
  c.normalized = normalized;
  c.margin_unit = 1.0;
  return c;
}

}  // namespace

ConstraintValue HeaveConstraint(const hq::HeaveFit& fit, const std::optional<hq::HeaveSpec>& spec) {
  if (!spec) {
    return LimitsCriterion(ConstraintKind::kHeave, 0.0,
                           "the specification has no height-response limits");
  }
  if (!fit.ok()) {
    return LimitsCriterion(ConstraintKind::kHeave, 0.0,
                           fmt::format("the height-rate fit is not valid ({}): {}",
                                       hq::ToString(fit.status), fit.message));
  }
  // Normalized as CONDUIT does: each limit's Level 1 value at 0 and its Level 2 value at 1 (a
  // limit without a Level 2 value, T_hdot1's, takes its Level 1 value as the unit).
  const hq::HeaveLimits& l = spec->limits;
  auto normalized = [](double v, double l1, double l2) {
    return (v - l1) / (std::isfinite(l2) ? l2 - l1 : l1);
  };
  ConstraintValue c = LimitsCriterion(
      ConstraintKind::kHeave,
      std::max(normalized(fit.t_hdot1_s, l.level1_t_hdot1_max_s, l.level2_t_hdot1_max_s),
               normalized(fit.tau_heq_s, l.level1_tau_heq_max_s, l.level2_tau_heq_max_s)));
  c.level = hq::HeaveLevel(fit, spec->limits);
  c.detail = fmt::format(
      "T_hdot1 {:.3f} s (Level 1 max {:g}), tau_heq {:.3f} s (max {:g}), r^2 {:.4f}, Level {}, "
      "grade {} limits",
      fit.t_hdot1_s, spec->limits.level1_t_hdot1_max_s, fit.tau_heq_s,
      spec->limits.level1_tau_heq_max_s, fit.r_squared, c.level.value_or(0),
      hq::ToString(spec->grade));
  return c;
}

ConstraintValue CouplingConstraint(const hq::CouplingResult& result,
                                   const std::optional<hq::CouplingSpec>& spec,
                                   std::string_view off_axis, std::string_view on_axis) {
  if (!spec) {
    return LimitsCriterion(ConstraintKind::kCoupling, 0.0,
                           "the specification has no coupling limits");
  }
  if (!result.ok()) return LimitsCriterion(ConstraintKind::kCoupling, 0.0, result.message);
  // Normalized: the Level 1 limit at 0, the Level 2 limit at 1 (without one, the Level 1 limit is
  // the unit: g = |ratio| / limit - 1, hq::CouplingG).
  const hq::CouplingLimits& l = spec->limits;
  ConstraintValue c =
      LimitsCriterion(ConstraintKind::kCoupling,
                      l.level2_max_ratio ? (std::abs(*result.ratio) - l.level1_max_ratio) /
                                               (*l.level2_max_ratio - l.level1_max_ratio)
                                         : hq::CouplingG(result, l));
  c.level = hq::CouplingLevel(result, spec->limits);
  c.detail = fmt::format(
      "{} {:+.2f} deg at {:.2f} s over {} {:+.2f} deg at {:.2f} s: ratio {:+.3f} (Level 1 within "
      "+-{:g}), Level {}{}, grade {} limits",
      off_axis, result.off_axis_peak_rad * kRadToDeg, result.t_off_axis_peak_s, on_axis,
      result.on_axis_change_rad * kRadToDeg, result.t_on_axis_s, *result.ratio,
      spec->limits.level1_max_ratio, c.level.value_or(0),
      spec->limits.level2_max_ratio ? "" : " (no Level 2 limit: 2 means not Level 1)",
      hq::ToString(spec->grade));
  return c;
}

ConstraintValue AttitudeHoldConstraint(const hq::AttitudeHoldResult& h) {
  ConstraintValue c;
  c.kind = ConstraintKind::kAttitudeHold;
  c.value = h.margin;
  c.feasible = h.holds;
  c.margin_unit = 1.0;  // in units of the tolerance band: a margin m narrows the band by m
  c.detail = h.summary;
  return c;
}

}  // namespace rotorhq
