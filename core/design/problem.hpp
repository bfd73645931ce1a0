#pragma once
/// \file
/// The design problem (aircraft, charts, settings, flight condition and the constraint registry of
/// constraints.hpp) and its evaluation for one design: the stages the constraints share (trim,
/// linearization and modes, the two nonlinear manoeuvres, bandwidth and phase delay, the four chart
/// points of the paper's roll and pitch quickness and bandwidth), then every registered constraint,
/// and the control-effort objective.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/analysis/blade_frequencies.hpp"
#include "core/analysis/flight_condition.hpp"
#include "core/analysis/linearize.hpp"
#include "core/analysis/modes.hpp"
#include "core/analysis/simulate.hpp"
#include "core/analysis/trim.hpp"
#include "core/design/constraints.hpp"
#include "core/design/design.hpp"
#include "core/hq/chart_set.hpp"
#include "core/hq/coupling.hpp"
#include "core/hq/distance.hpp"
#include "core/hq/heave.hpp"
#include "core/hq/metrics.hpp"
#include "core/hq/response_type.hpp"
#include "core/model/progress.hpp"

namespace rotorhq {

/// The two predefined moderate-amplitude manoeuvres: step-like (ramp-to-hold) pilot attitude
/// commands.
struct ManeuverSettings {
  double roll_amplitude_rad =
      20.0 * 3.14159265358979323846 / 180.0;  ///< lateral: commanded roll attitude
  double pitch_amplitude_rad =
      10.0 * 3.14159265358979323846 / 180.0;  ///< longitudinal: commanded pitch
  double ramp_s = 0.2;                        ///< ramp time of the step-like input
  double duration_s = 4.0;                    ///< simulated time of each manoeuvre
  /// Yaw quickness: a pedal pulse of this yaw-rate command (ramped on and off over ramp_s) held
  /// for yaw_pulse_s, simulated for duration_s; the default turns the heading about 30 deg.
  double yaw_rate_command_rad_s = 60.0 * 3.14159265358979323846 / 180.0;
  double yaw_pulse_s = 0.5;
  /// Height response: a step of collective (rad, no ramp), simulated over ADS-33's 5 s fit window.
  double collective_step_rad = 1.0 * 3.14159265358979323846 / 180.0;
  double sample_rate_hz = 200.0;  ///< output samples (quickness peaks are refined between them)
  double relative_tolerance =
      1e-8;  ///< CVODE tolerance: tight, because gradients difference these runs
  void Validate() const;
};

/// Control effort J = sum over the two manoeuvres of integral_0^T sum_{c = theta0, theta1c,
/// theta1s} [ (delta theta_c / 1 deg)^2 + (tau_r * theta_c' / 1 deg)^2 ] dt  (deg^2 s): squared
/// swashplate displacements from trim plus squared rates weighted by tau_r^2 (the displacement the
/// rate would make in tau_r seconds).
struct ObjectiveSettings {
  double rate_time_constant_s = 0.1;  ///< tau_r
  void Validate() const;
};

struct ProblemSettings {
  ManeuverSettings maneuvers;
  ObjectiveSettings objective;
  ConstraintSettings constraints;
};

/// Everything the evaluation needs besides the design.
struct Problem {
  Aircraft aircraft;
  /// Must contain every chart a constraint names (ChartIdOf); its height-response and coupling
  /// limits are those criteria's limits.
  hq::ChartSet charts;
  ProblemSettings settings;
  /// The condition every design of the problem is trimmed at (the baseline and each perturbed one).
  FlightCondition condition = FlightCondition::Hover();
  /// The constraints g_j(design) <= 0, in the order Evaluation::constraints lists their values.
  ConstraintRegistry constraints = DefaultConstraints();
};

/// A chart constraint that cannot use the chart its setting names: the ConstraintSettings key
/// (ConstraintDefinition::chart_setting_key, e.g. "roll_quickness_chart") and what is wrong, a
/// sentence fragment without the final stop.
struct ChartMismatch {
  std::string setting;
  std::string problem;
};

/// The first chart constraint of `constraints` whose chart (as `settings` name it) is missing from
/// `charts`, or is not a chart of the constraint's axis and kind (quickness and bandwidth
/// constraints); std::nullopt when every chart fits. `spec_name` names the chart set in the
/// message, e.g. "the built-in specification".
std::optional<ChartMismatch> FindChartMismatch(const ConstraintRegistry& constraints,
                                               const ConstraintSettings& settings,
                                               const hq::ChartSet& charts,
                                               std::string_view spec_name);

/// The one assembly of a problem (commands, the workbench and session files all use it): the
/// aircraft, the settings, the charts and the constraints (the paper's set by default), the
/// settings validated and every constraint's chart checked (FindChartMismatch). Throws
/// std::invalid_argument with one sentence, e.g. "problem.constraints.roll_quickness_chart: chart
/// "x" is not in the problem's charts (it has: ...)." The flight condition is hover.
Problem MakeProblem(const Aircraft& aircraft, const ProblemSettings& settings, hq::ChartSet charts,
                    std::string_view spec_name = "the problem's charts",
                    ConstraintRegistry constraints = DefaultConstraints());

/// A design's point on one chart and its geometry relative to the Level 1 boundary.
struct ChartEvaluation {
  std::string chart_id;
  hq::ChartPoint point;  ///< SI
  hq::LevelResult level;
  hq::BoundaryDistance distance;  ///< to the Level 1 boundary (Eq. (3)); g = distance.g
  bool defined = false;  ///< false when the metric behind the point is undefined (see note)
  std::string note;
};

/// One manoeuvre: its nonlinear simulation and what is derived from it.
struct ManeuverEvaluation {
  SimulationResult simulation;
  hq::QuicknessResult quickness;
  double control_effort = 0;  ///< this manoeuvre's share of J, deg^2 s
};

enum class EvaluationStatus { kOk, kTrimFailed, kSimulationFailed, kCancelled };

/// The optimizer's phases (CONDUIT's): make the hard constraints hold, then the soft ones, then
/// minimize the objective.
enum class ObjectivePhase {
  kFeasibility,  ///< minimize the sum of the hard constraints' violations
  kSoft,         ///< minimize the soft ones' violations, the hard ones held
  kObjective,    ///< minimize Evaluation::goal(), the hard and the met soft ones held
};

struct Evaluation {
  Design design;
  EvaluationStatus status = EvaluationStatus::kOk;
  std::string message;  ///< one sentence when status != kOk
  TrimResult trim;
  BladeFrequencies frequencies;
  Linearization linearization;
  ModeSet closed_loop_modes;
  ManeuverEvaluation roll, pitch;
  hq::BandwidthResult roll_bandwidth, pitch_bandwidth;
  /// Response type of the roll and pitch axes: does the closed loop hold attitude (ACAH)?
  hq::AttitudeHoldResult roll_hold, pitch_hold;
  ChartEvaluation roll_quickness, pitch_quickness, roll_bandwidth_chart, pitch_bandwidth_chart;
  /// Yaw (rate command, heading hold): the heading's response to pedal, and the pedal pulse (its
  /// simulation is empty unless a constraint needs it, kYawPulse).
  hq::BandwidthResult yaw_bandwidth;
  ChartEvaluation yaw_bandwidth_chart, yaw_quickness;
  ManeuverEvaluation yaw;
  /// The height response to the collective step (kCollectiveStep; empty otherwise).
  SimulationResult heave_simulation;
  hq::HeaveFit heave;
  /// Pitch due to roll (the roll manoeuvre) and roll due to pitch (the pitch manoeuvre).
  hq::CouplingResult pitch_due_to_roll, roll_due_to_pitch;
  /// One value per definition of the problem's registry, in its order, when status == kOk.
  std::vector<ConstraintValue> constraints;
  double control_effort = 0;  ///< J, deg^2 s
  double violation = 0;       ///< sum of max(g_j, 0) over the known hard constraints
  int unknown_constraints =
      0;  ///< hard constraints that cannot be evaluated (each makes the design infeasible)
  bool feasible = false;      ///< every hard constraint known and g <= 0
  double soft_violation = 0;  ///< sum of max(g_j, 0) over the known soft constraints
  int unknown_soft = 0;       ///< soft constraints that cannot be evaluated (each counts as unmet)
  /// ConstraintSettings::objective_weight times the sum of g over the known objective-class
  /// constraints, deg^2 s.
  double objective_terms = 0;
  /// Every soft constraint known and g <= 0.
  bool soft_met() const { return unknown_soft == 0 && soft_violation <= 0.0; }
  /// The objective phase's objective: J + objective_terms (J alone when no constraint is of the
  /// objective class: the paper's).
  double goal() const { return control_effort + objective_terms; }
  /// The optimization objective of the phase this design is in by itself: the sum of hard
  /// violations when infeasible, else the soft violations when a soft constraint is unmet, else
  /// goal(). (The optimizer's phase can differ: it goes on to the objective when the soft
  /// constraints cannot be met.)
  double objective() const;
  /// The objective of `phase`: the hard violation, the soft violation, or goal().
  double objective(ObjectivePhase phase) const;
  double seconds = 0;  ///< wall time of the evaluation
  /// CPU time of the second thread of its manoeuvres (EvaluateOptions::threads >= 2; else 0): the
  /// caller's thread's CPU time does not include it.
  double worker_cpu_seconds = 0;
  bool ok() const { return status == EvaluationStatus::kOk; }
};

/// The stages of Evaluate that EvaluateOptions::progress counts.
inline constexpr double kEvaluationStages = 5;

struct EvaluateOptions {
  /// Called between the evaluation's stages with (stages done, kEvaluationStages): trim,
  /// linearization and modes; the small-amplitude metrics; the roll manoeuvre; the pitch
  /// manoeuvre; the pedal pulse and collective step (when needed). During a manoeuvre it is called
  /// at every output sample, `done` counting the part of the manoeuvre simulated. Return false to
  /// cancel (status kCancelled).
  Progress progress;
  /// The closed-loop modes of a neighbouring design: the rotor groups follow them (continuation,
  /// modes.hpp); nullptr: identified at this design alone.
  const ModeSet* reference_modes = nullptr;
  /// Threads for the nonlinear manoeuvres (roll, pitch, and the pedal pulse and collective step
  /// when needed): 1 runs them one after another on the caller's thread; 2 or more runs half of them
  /// on a second thread (an evaluation's wall time ~0.6x on two cores; the results are identical).
  /// Callers that already spread evaluations over the cores (a gradient's perturbed designs, a
  /// study's points) leave it at 1.
  int threads = 1;
  /// Options for an evaluation that is the only work in flight: threads = kEvaluationThreads.
  static EvaluateOptions OnTheCores();
};

/// The threads of an evaluation that is the only work in flight (the optimizer's candidates, the
/// workbench's, the commands'): the two cores rotorhq is built for.
inline constexpr int kEvaluationThreads = 2;

inline EvaluateOptions EvaluateOptions::OnTheCores() {
  EvaluateOptions o;
  o.threads = kEvaluationThreads;
  return o;
}

/// One constraint's value from the shared stages of an evaluation (`stages`: a whole Evaluation, or
/// the linearization products a gradient differences): the definition's function, with its id and
/// kind set, a non-finite value made unknown (never feasible, not a NaN that compares as
/// satisfied), and `feasible` = known and g <= 0 (what the evaluation's feasibility counts).
ConstraintValue EvaluateConstraint(const ConstraintDefinition& definition, const Problem& problem,
                                   const Evaluation& stages);

/// "feasibility", "soft", "objective" (what records store).
std::string_view ToString(ObjectivePhase phase);

/// The phase a design is in by itself: infeasible, soft constraints unmet, or neither.
ObjectivePhase ObjectivePhaseOf(const Evaluation& ev);

/// Sets an evaluation's violation, soft violation, objective terms, unknown counts and feasibility
/// from its constraint values (their classes and whether they are on) and `settings`' objective
/// weight.
void SumConstraints(Evaluation& ev, const ConstraintSettings& settings);

/// Evaluates one design: trim at the problem's condition, linearization, modes, both manoeuvres,
/// bandwidths, charts (the stages shared by the constraints), then every definition of the
/// problem's registry, and the objective. Never throws for numerical failure (the status says what
/// failed); throws std::invalid_argument for a design outside its bounds, a chart missing from the
/// problem or a flight condition trim does not support.
Evaluation Evaluate(const Problem& problem, const Design& design,
                    const EvaluateOptions& options = {});

/// Control effort of a sampled swashplate history: t (s), controls (N x 3: theta0, theta1c, theta1s
/// as perturbations from trim, rad); rates by central differences, trapezoidal integration (deg^2
/// s).
double ControlEffort(const std::vector<double>& t_s, const Eigen::MatrixXd& controls_rad,
                     const ObjectiveSettings& settings);
/// The same for any scalar type of core/model/scalar.hpp (with jets: its exact derivatives).
template <class S>
S ControlEffortT(const std::vector<double>& t_s,
                 const Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>& controls_rad,
                 const ObjectiveSettings& settings);

/// Chart point and geometry of `point` on `chart` (Level, signed distance to the Level 1 boundary).
ChartEvaluation PlaceOnChart(const hq::Chart& chart, hq::ChartPoint point);

/// The stability constraint of rotor group `group` (g = Re lambda + margin of its least stable
/// mode, its own or a coupled one, 1/s); a group that is not identified gives an unknown
/// constraint.
ConstraintValue RotorStabilityConstraint(const ModeSet& modes, RotorGroup group,
                                         const ConstraintSettings& s);

/// The closed-loop stability constraint: every mode that is neither a rotor mode nor a
/// command-model pole (g = Re lambda + margin of the least stable, 1/s).
ConstraintValue ClosedLoopStabilityConstraint(const ModeSet& modes, const ConstraintSettings& s);

/// The eight rotor-group stability constraints (AllRotorGroups() order) and the closed-loop one.
std::vector<ConstraintValue> StabilityConstraints(const ModeSet& modes,
                                                  const ConstraintSettings& s);

/// The constraint of a chart point: g = the signed distance to the Level 1 boundary (Eq. (3)), or
/// one chart unit of violation when the metric behind the point is undefined.
ConstraintValue ChartConstraint(const ChartEvaluation& e, const hq::Chart& chart);

/// Names of the unknown constraints of an evaluation with their reasons, "; "-separated ("" if
/// none).
std::string UnknownConstraintsText(const Evaluation& ev);

/// The response type of the roll and pitch axes of a closed loop (hq::CheckAttitudeHold on phi /
/// phi_m for the lateral input, theta / theta_m for the longitudinal one).
std::array<hq::AttitudeHoldResult, 2> AttitudeHolds(const LinearModel& closed_loop);

/// The design's point on a bandwidth chart (the phase delay taken as 0, with a note, when the phase
/// does not cross -180 deg); undefined, with the reason, when the bandwidth is.
ChartEvaluation BandwidthChartPoint(const hq::Chart& chart, const hq::BandwidthResult& bandwidth);

/// The height-response criterion: g = hq::HeaveG of the fit against the specification's limits;
/// unknown (with the reason) when the fit is not valid or the specification has no limits.
ConstraintValue HeaveConstraint(const hq::HeaveFit& fit, const std::optional<hq::HeaveSpec>& spec);

/// A coupling criterion: g = hq::CouplingG (|ratio| / the Level 1 limit - 1); unknown when the
/// ratio is undefined or the specification has no limits. The axes name the detail's attitudes.
ConstraintValue CouplingConstraint(const hq::CouplingResult& result,
                                   const std::optional<hq::CouplingSpec>& spec,
                                   std::string_view off_axis, std::string_view on_axis);

/// An attitude-hold constraint: g = the hold margin (<= 0 when the attitude stays within 10 % of
/// the command for 6 s; in units of that tolerance).
ConstraintValue AttitudeHoldConstraint(const hq::AttitudeHoldResult& hold);

/// The value of constraint `id` in `ev`, or nullptr (not registered, or the evaluation failed).
const ConstraintValue* FindConstraint(const Evaluation& ev, std::string_view id);
/// The value of constraint `id` in `ev`; throws std::invalid_argument naming the id when absent.
const ConstraintValue& ConstraintValueOf(const Evaluation& ev, std::string_view id);

/// The pilot input of manoeuvre `axis` (kLateral for roll, kLongitudinal for pitch).
StepInput ManeuverInput(const ManeuverSettings& s, int axis);

/// The pedal pulse of the yaw quickness manoeuvre: yaw_rate_command_rad_s ramped on at 0 and off
/// at yaw_pulse_s (two summed steps).
std::vector<StepInput> YawPulseInputs(const ManeuverSettings& s);

/// The heading's response to pedal of a closed loop as a rate response type (ADS-33: the lesser
/// of gain and phase bandwidth).
hq::BandwidthResult YawBandwidth(const LinearModel& closed_loop);

/// The small-amplitude response behind an axis's bandwidth chart: the pilot input, the closed
/// loop's output (its attitude), the response type the chart assumes and where an evaluation keeps
/// the result (roll and pitch: attitude command; yaw: heading from the pedal's rate command).
struct BandwidthLeg {
  int input;
  int output;
  hq::ResponseType type;
  hq::BandwidthResult Evaluation::*result;
};
/// For kLateral, kLongitudinal or kPedal (std::invalid_argument otherwise).
BandwidthLeg BandwidthLegOf(int axis);
/// The bandwidth of `leg` on a closed loop.
hq::BandwidthResult ComputeBandwidth(const LinearModel& closed_loop, const BandwidthLeg& leg);

/// The height rate (m/s, up positive, relative to trim) of a nonlinear simulation's samples: the
/// body velocities rotated by the Euler angles.
std::vector<double> HeightRate(const SimulationResult& sim, const TrimResult& trim);

/// The coupling of a manoeuvre: the off-axis attitude's peak within 4 s over the on-axis change at
/// 4 s (hq::ComputeCoupling), attitudes relative to trim. Undefined (with the reason) for a
/// simulation shorter than 4 s.
hq::CouplingResult ManeuverCoupling(const SimulationResult& sim, const TrimResult& trim,
                                    int on_axis_state, int off_axis_state);

/// The signals whose extrema give a manoeuvre's quickness (the attitude, then its body rate: phi, p
/// for kLateral; theta, q for kLongitudinal; psi, r for kPedal), for SimulationOptions::watch and
/// hq::ComputeQuickness.
std::vector<WatchedSignal> QuicknessSignals(int axis);
/// The pilot's inputs of an axis's quickness manoeuvre: the attitude step (kLateral,
/// kLongitudinal) or the pedal pulse (kPedal).
std::vector<StepInput> QuicknessManeuverInputs(const ManeuverSettings& s, int axis);

/// CVODE options of the manoeuvres: their duration, sample rate and relative tolerance.
SimulationOptions ManeuverSimulationOptions(const ManeuverSettings& s);

/// The control effort of a simulated manoeuvre: its swashplate history (theta0, theta1c, theta1s)
/// as perturbations from `trim`, through ControlEffort.
double ManeuverControlEffort(const SimulationResult& sim, const TrimResult& trim,
                             const ObjectiveSettings& s);

std::string_view ToString(EvaluationStatus status);

}  // namespace rotorhq
