#include "ui/model/snapshot_builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/design/gradient.hpp"
#include "core/hq/normalize.hpp"
#include "core/model/controls.hpp"
#include "core/model/state.hpp"
#include "core/model/units.hpp"
#include "ui/render/format.hpp"

namespace rotorhq::ui {
namespace {

// Short names of the constraints by id; any other constraint shows its id.
std::string ShortName(std::string_view id) {
  static constexpr std::array<std::pair<std::string_view, const char*>, 14> kShort = {{
      {kFlapCollectiveStability, "flap coll stab"},
      {kFlapRegressiveStability, "flap regr stab"},
      {kFlapProgressiveStability, "flap prog stab"},
      {kFlapDifferentialStability, "flap diff stab"},
      {kLagCollectiveStability, "lag coll stab"},
      {kLagRegressiveStability, "lag regr stab"},
      {kLagProgressiveStability, "lag prog stab"},
      {kLagDifferentialStability, "lag diff stab"},
      {kClosedLoopStability, "closed loop"},
      {kRollAttitudeHold, "roll att hold"},
      {kPitchAttitudeHold, "pitch att hold"},
      {kHeaveResponse, "heave resp"},
      {kPitchDueToRoll, "pitch/roll coupl"},
      {kRollDueToPitch, "roll/pitch coupl"},
  }};
  for (const auto& [full, short_name] : kShort) {
    if (full == id) return short_name;
  }
  return std::string(id);
}

std::string ShortTitle(const hq::Chart& c) {
  std::string axis(hq::ToString(c.axis));
  if (!axis.empty()) axis[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(axis[0])));
  return fmt::format("{} {}, {}", axis, hq::ToString(c.kind),
                     c.mte == hq::Mte::kTargetAcquisitionAndTracking ? "TA&T" : "all other MTEs");
}

ChartView MakeChartView(const hq::Chart& chart, const ChartEvaluation* ce) {
  ChartView v;
  v.chart = chart;
  v.short_title = ShortTitle(chart);
  if (!ce) {
    v.note = "not evaluated yet";
    return v;
  }
  v.note = ce->note;
  if (!ce->defined) return v;
  v.has_point = true;
  v.point = ce->point;
  v.level = ce->level.level;
  v.outside_domain = ce->level.outside_domain;
  v.has_foot = true;
  v.foot = ce->distance.foot;
  v.g = ce->distance.g;
  if (v.note.empty() && ce->level.outside_domain) v.note = ce->level.reason;
  return v;
}

// "+23", never "-0".
std::string Signed(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  double r = std::round(v * scale) / scale;
  if (r == 0) r = 0;  // -0 reads as a violation
  return fmt::format("{:+.{}f}", r, decimals);
}

// The margins (-g) of `c` to the real Level 1 boundary and to the one the design margin `m` moved:
// in % of the Level 1-2 width for normalized constraints, in g's units for the others.
void SetMargins(ConstraintRow& r, const ConstraintValue& c, double m) {
  if (!(m > 0) || !c.known || !c.on) return;
  if (c.normalized) {
    const std::string real = Signed(-100.0 * *c.normalized, 0);
    const std::string shifted = Signed(-100.0 * (*c.normalized + m), 0);
    r.margins = fmt::format("L1 {} % / shifted {} %", real, shifted);
    r.margins_short = fmt::format("{} / {} %", real, shifted);
    return;
  }
  const std::string real = Signed(-c.boundary_value, 3), shifted = Signed(-c.value, 3);
  const std::string unit = r.unit == "-" ? std::string() : " " + r.unit;
  r.margins = fmt::format("L1 {} / shifted {}{}", real, shifted, unit);
  r.margins_short = fmt::format("{} / {}", real, shifted);
}

std::vector<double> Column(const Eigen::MatrixXd& m, int col, double offset, double scale) {
  std::vector<double> out;
  if (col < 0 || col >= m.cols()) return out;
  out.reserve(static_cast<std::size_t>(m.rows()));
  for (Eigen::Index i = 0; i < m.rows(); ++i) out.push_back((m(i, col) - offset) * scale);
  return out;
}

std::vector<double> Scaled(const std::vector<double>& v, double scale) {
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[i] * scale;
  return out;
}

}  // namespace

ConstraintState Classify(double g, bool feasible) {
  if (!std::isfinite(g)) return ConstraintState::kUnknown;
  if (!feasible || g > 0) return ConstraintState::kViolated;
  return g > -kActiveBand ? ConstraintState::kActive : ConstraintState::kSatisfied;
}

std::string SoftUnmetNames(const Evaluation& ev) {
  std::string text;
  for (const ConstraintValue& c : ev.constraints) {
    if (!c.on || c.cls != ConstraintClass::kSoft || (c.known && c.value <= 0.0)) continue;
    text += (text.empty() ? "" : ", ") + c.name;
  }
  return text;
}

std::string BaseName(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::vector<DesignRow> DesignRows(const Workbench& wb, const Design& shown, const Evaluation* ev) {
  std::vector<DesignRow> rows;
  const WorkbenchDocument& doc = wb.document();
  for (int i = 0; i < kNumDesignVariables; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const DesignVariableInfo& info = DesignTable()[k];
    DesignRow r;
    r.name = std::string(info.name);
    r.symbol = std::string(info.symbol);
    r.link = std::string(info.link);
    r.unit = std::string(info.unit);
    r.description = std::string(info.description);
    r.value = shown[i];
    r.initial = doc.initial_design[i];
    r.lower = doc.bounds.lower[k];
    r.upper = doc.bounds.upper[k];
    r.step = wb.Step(i);
    r.frozen = doc.optimizer.frozen[k];
    if (ev && ev->ok()) {
      if (i == kFlapStiffness) {
        r.coupled_frequency_per_rev = ev->frequencies.flap_per_rev;
        r.frequency_label = "flap";
      } else if (i == kLagStiffness) {
        r.coupled_frequency_per_rev = ev->frequencies.lag_per_rev;
        r.frequency_label = "lag";
      }
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<ConstraintRow> ConstraintRows(const Problem& problem, const Evaluation& ev,
                                          const OptimizerSettings& settings,
                                          const IterationRecord* record) {
  std::vector<ConstraintRow> rows;
  for (std::size_t i = 0; i < ev.constraints.size(); ++i) {
    const ConstraintValue& c = ev.constraints[i];
    ConstraintRow r;
    r.name = c.name;
    r.short_name = ShortName(c.name);
    // An unknown constraint (a rotor mode that cannot be identified) has no g to show.
    r.g = c.known ? c.value : std::numeric_limits<double>::quiet_NaN();
    r.state = Classify(r.g, c.feasible);
    const ConstraintKind kind = c.kind;
    const ConstraintDefinition* def = problem.constraints.Find(c.name);
    // The problem's classes, not the evaluation's: after a class edit the row says the new class
    // at once, while its values (of the evaluation) may still be out of date.
    r.cls = def ? ClassOf(*def, problem.settings.constraints) : c.cls;
    r.on = def ? IsOn(*def, problem.settings.constraints) : c.on;
    r.level = c.level;
    r.detail = c.detail;
    // How the optimizer differentiates this row: the roll and pitch quickness by their methods,
    // with `exact` the linearization's rows and the yaw quickness exactly too, the rest by finite
    // differences; a fallback of the step to this design is marked with '*'.
    const std::string_view planned =
        def ? PlannedGradientLabel(*def, settings.roll_quickness_gradient,
                                   settings.pitch_quickness_gradient)
            : std::string_view("fd");
    r.gradient.assign(planned);
    if (record) {
      for (const GradientFallback& f : record->fallbacks) {
        if (f.constraint != c.name) continue;
        const bool quickness = def && def->gradient == ConstraintGradientPath::kQuickness;
        // The step to this design took the full gradient (quickness) or differences here.
        r.gradient = quickness ? "full*" : "fd*";
        r.fallback = fmt::format("* {} failed, {} used: {}", f.method,
                                 quickness ? "full gradient" : "finite differences", f.reason);
      }
    }
    if (kind == ConstraintKind::kQuickness || kind == ConstraintKind::kBandwidth) {
      r.unit = std::string(1, '-');  // (not = "-": GCC 12 -O3 warns falsely, -Wrestrict, PR105329)
      const ChartEvaluation* found = FindChartEvaluation(problem, ev, c.name);
      if (!found || !found->defined) {
        r.value_text = "undefined";
        r.undefined_point = r.on && c.on && c.known;
      } else {
        const ChartEvaluation& ce = *found;
        const hq::Chart& chart = problem.charts.Get(ce.chart_id);
        r.value_text =
            kind == ConstraintKind::kQuickness
                ? fmt::format("{} {}, {} {}", FormatFixed(ce.point.x * chart.x.display_per_unit, 1),
                              chart.x.display_unit,
                              FormatFixed(ce.point.y * chart.y.display_per_unit, 2),
                              chart.y.display_unit)
                : fmt::format("{} {}, {} {}", FormatFixed(ce.point.x * chart.x.display_per_unit, 2),
                              chart.x.display_unit,
                              FormatFixed(ce.point.y * chart.y.display_per_unit, 3),
                              chart.y.display_unit);
      }
    } else if (kind == ConstraintKind::kAttitudeHold) {
      r.unit = std::string(1, '-');
      const hq::AttitudeHoldResult& h =
          def && def->axis == kLongitudinal ? ev.pitch_hold : ev.roll_hold;
      r.value_text = h.t_reach_s ? fmt::format("{}-{} % held", FormatFixed(100.0 * h.min_ratio, 0),
                                               FormatFixed(100.0 * h.max_ratio, 0))
                                 : std::string("not reached");
    } else if (kind == ConstraintKind::kHeave) {
      r.unit = std::string(1, '-');
      r.value_text = ev.heave.ok()
                         ? fmt::format("T {} s, τ {} s", FormatFixed(ev.heave.t_hdot1_s, 2),
                                       FormatFixed(ev.heave.tau_heq_s, 2))
                         : std::string("fit not valid");
    } else if (kind == ConstraintKind::kCoupling) {
      r.unit = std::string(1, '-');
      const hq::CouplingResult& k =
          def && def->axis == kLongitudinal ? ev.roll_due_to_pitch : ev.pitch_due_to_roll;
      r.value_text = k.ratio ? fmt::format("ratio {}", FormatFixed(*k.ratio, 3)) : "undefined";
    } else if (kind == ConstraintKind::kCustom) {
      r.unit = std::string(1, '-');
      r.value_text = c.known ? FormatFixed(c.value, 3) : "unknown";
    } else {
      r.unit = "1/s";
      const double margin = kind == ConstraintKind::kRotorStability
                                ? problem.settings.constraints.rotor_stability_margin_per_s
                                : problem.settings.constraints.closed_loop_margin_per_s;
      r.value_text = c.known ? fmt::format("Re λ {} 1/s", FormatFixed(c.boundary_value - margin, 3))
                             : "unknown";
    }
    // The fallback first: it is what the user must not miss when the detail is cut to the width.
    if (!r.fallback.empty()) r.detail = r.fallback + (r.detail.empty() ? "" : "; " + r.detail);
    if (!r.on || !c.on) {
      // Not evaluated: no value to show, whatever the evaluation holds.
      r.g = std::numeric_limits<double>::quiet_NaN();
      r.state = ConstraintState::kUnknown;
      r.value_text = "off";
      r.level.reset();
      r.detail = "switched off: not evaluated (e switches it on)";
    } else {
      SetMargins(r, c, problem.settings.constraints.design_margin);
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

TimeHistoryView TimeHistory(const Problem& problem, const Evaluation& ev, int maneuver,
                            const ModelResponses* overlay) {
  TimeHistoryView t;
  const bool roll = maneuver == 0;
  const ManeuverEvaluation& m = roll ? ev.roll : ev.pitch;
  const SimulationResult& sim = m.simulation;
  t.maneuver = roll ? "roll" : "pitch";
  const ManeuverSettings& ms = problem.settings.maneuvers;
  t.input = roll ? fmt::format("{} deg lateral attitude step",
                               FormatShort(ms.roll_amplitude_rad * kRadToDeg, 3))
                 : fmt::format("{} deg longitudinal attitude step",
                               FormatShort(ms.pitch_amplitude_rad * kRadToDeg, 3));
  t.primary_label = "full nonlinear";
  if (sim.time_s.empty()) return t;
  const int att = roll ? kPhi : kTheta, rate = roll ? kP : kQ;
  const int swash_col =
      roll ? 1 : 2;  // nonlinear outputs: theta0, theta1c, theta1s, theta_tr (absolute)
  const double swash_trim = roll ? ev.trim.controls.theta1c : ev.trim.controls.theta1s;
  const ManeuverResponse* ov = overlay ? (roll ? &overlay->roll : &overlay->pitch) : nullptr;
  if (ov) {
    t.overlay_label = ov->label.empty() ? overlay->label : ov->label;
    if (!ov->note.empty()) t.overlay_label += fmt::format(" ({})", ov->note);
  }
  auto channel = [&](const char* name, const char* unit, std::vector<double> y,
                     const std::vector<double>* oy) {
    TimeChannel c;
    c.name = name;
    c.unit = unit;
    c.primary = {t.primary_label, sim.time_s, std::move(y)};
    if (ov && oy && !oy->empty())
      c.overlay = Series{t.overlay_label, ov->t_s, Scaled(*oy, kRadToDeg)};
    return c;
  };
  t.channels.push_back(channel(roll ? "φ" : "θ", "deg",
                               Column(sim.states, att, ev.trim.state[att], kRadToDeg),
                               ov ? &ov->attitude_rad : nullptr));
  t.channels.push_back(channel(roll ? "p" : "q", "deg/s", Column(sim.states, rate, 0.0, kRadToDeg),
                               ov ? &ov->rate_rad_s : nullptr));
  t.channels.push_back(channel(roll ? "θ1c" : "θ1s", "deg",
                               Column(sim.outputs, swash_col, swash_trim, kRadToDeg),
                               ov ? &ov->swashplate_rad : nullptr));
  return t;
}

Snapshot BuildSnapshot(const SnapshotSources& src) {
  const Workbench& wb = *src.workbench;
  const ViewState& view = *src.view;
  const Problem& problem = *wb.problem();
  const WorkbenchDocument& doc = wb.document();
  Snapshot s;
  s.session_name = BaseName(wb.path());
  s.modified = wb.modified();
  const Evaluation* ev = src.evaluation && src.evaluation->ok() ? src.evaluation : nullptr;
  s.design = DesignRows(wb, src.shown_design, ev);
  s.selected = std::clamp(view.selected, 0, kNumDesignVariables - 1);

  // Charts, with the trail of the entries recorded before the one shown.
  const int end = view.history_cursor ? *view.history_cursor : static_cast<int>(doc.history.size());
  constexpr int kTrailLength = 24;
  const std::vector<ProblemChart>& charts = wb.charts();
  for (std::size_t c = 0; c < charts.size(); ++c) {
    ChartView cv = MakeChartView(problem.charts.Get(charts[c].chart_id),
                                 ev ? FindChartEvaluation(*ev, charts[c]) : nullptr);
    if (src.evaluation && !src.evaluation->ok()) cv.note = src.evaluation->message;
    if (const ConstraintDefinition* d = problem.constraints.Find(charts[c].constraint);
        d && !IsOn(*d, problem.settings.constraints)) {
      cv.has_point = cv.has_foot = false;
      cv.note = "switched off: not evaluated";
    }
    cv.design_margin = problem.settings.constraints.design_margin;
    if (cv.design_margin > 0) {
      try {
        cv.shifted_level1 = hq::ShiftedLevel1Boundary(cv.chart, cv.design_margin);
      } catch (const std::invalid_argument&) {
        cv.shifted_level1.clear();  // a margin out of range never gets here (Validate)
      }
    }
    for (int k = std::max(0, end - kTrailLength); k < end; ++k) {
      if (doc.history[static_cast<std::size_t>(k)].design == src.shown_design) continue;
      const ChartMarks& marks = wb.marks()[static_cast<std::size_t>(k)];
      if (c < marks.points.size() && marks.points[c]) cv.trail.push_back(*marks.points[c]);
    }
    s.charts.push_back(std::move(cv));
  }
  s.focused_chart =
      std::clamp(view.focused_chart, 0, std::max(0, static_cast<int>(charts.size()) - 1));
  s.chart_layout = view.chart_layout;
  s.compact_main = view.compact_main;
  s.compact_side = view.compact_side;
  s.constraint_page = view.constraint_page;
  s.summary.design_margin = problem.settings.constraints.design_margin;

  if (ev) {
    // The record of the design shown (browsed, or the newest one of the current design).
    const IterationRecord* record = nullptr;
    if (view.history_cursor) {
      record = &doc.history[static_cast<std::size_t>(*view.history_cursor)];
    } else {
      for (auto it = doc.history.rbegin(); it != doc.history.rend(); ++it) {
        if (it->design == src.shown_design) {
          record = &*it;
          break;
        }
      }
    }
    s.constraints = ConstraintRows(problem, *ev, doc.optimizer, record);
    s.summary.evaluated = true;
    s.summary.objective = ev->objective();
    s.summary.control_effort = ev->control_effort;
    s.summary.violation = ev->violation;
    s.summary.feasible = ev->feasible;
    s.summary.phase = std::string(ToString(ObjectivePhaseOf(*ev)));
    if (record && record->phase == ToString(ObjectivePhase::kObjective) &&
        ObjectivePhaseOf(*ev) == ObjectivePhase::kSoft) {
      // The optimizer gave up on the soft constraints and went on with the objective.
      s.summary.phase = record->phase;
      s.summary.soft_unmet = SoftUnmetNames(*ev);
    }
    s.summary.evaluation_seconds = ev->seconds;
    s.time_history = TimeHistory(problem, *ev, view.maneuver, src.overlay);
  } else {
    for (const ConstraintDefinition& d : problem.constraints) {
      ConstraintRow r;
      r.name = d.id;
      r.short_name = ShortName(d.id);
      r.state = ConstraintState::kUnknown;
      r.g = std::numeric_limits<double>::quiet_NaN();  // no value, not a 0 that reads as met
      r.cls = ClassOf(d, problem.settings.constraints);
      r.on = IsOn(d, problem.settings.constraints);
      s.constraints.push_back(r);
    }
    if (src.evaluation && !src.evaluation->ok()) {
      s.summary.failure =
          fmt::format("{}: {}", ToString(src.evaluation->status), src.evaluation->message);
    } else if (!src.evaluation_error.empty()) {
      s.summary.failure = src.evaluation_error;
    }
    s.time_history.maneuver = view.maneuver == 0 ? "roll" : "pitch";
  }

  s.selected_constraint = std::clamp(view.selected_constraint, 0,
                                     std::max(0, static_cast<int>(s.constraints.size()) - 1));
  s.optimizer = src.optimizer;
  s.status = src.status;
  s.status.out_of_date = src.out_of_date;
  if (view.history_cursor) {
    const int i = *view.history_cursor;
    const IterationRecord& r = doc.history[static_cast<std::size_t>(i)];
    s.history = {true, i, static_cast<int>(doc.history.size()), r.kind, r.k};
  } else {
    s.history.count = static_cast<int>(doc.history.size());
  }
  s.prompt = src.prompt;
  s.confirm = src.confirm;
  s.help_visible = view.help;
  s.log.visible = view.log;
  s.log.lines = src.log;
  s.log.scroll = view.log_scroll;
  s.read_only = src.read_only;
  s.display = src.display;
  s.tick = src.tick;
  return s;
}

}  // namespace rotorhq::ui
