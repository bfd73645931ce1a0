#pragma once
/// \file
/// Constraint gradients for the optimizer (the heart of the reference paper).
///
/// Quickness constraints: g = alpha D on the chart (x = attitude change at the first valley, y =
/// peak rate / peak attitude change). Every method composes its estimates of dx/dX_i and dy/dX_i
/// with the geometric terms of the baseline distance, Eq. (4): dg/dX_i = dg/dx dx/dX_i + dg/dy
/// dy/dX_i.
///  - full: one-sided finite differences of the full nonlinear trim + simulation (step 0.1 % of
///    |X_i| with a floor near zero); full-central: central differences (the accuracy reference).
///  - tf3, tf21, tf31: frequency responses of the baseline and perturbed full linearized closed
///    loops, each fitted by a low-order transfer function (Eqs. (5)-(7)); the fits are simulated
///    for the same pilot input and their chart points differenced (the paper's steps 1-5). The
///    perturbed fits are warm-started from the baseline fit.
///  - ss4, ss10, ss14: the full linearized closed loop condensed onto the states of Eq. (11)
///    (Eqs. (8)-(9)), simulated and differenced the same way.
///  - exact: no differences at all: the trim's and the manoeuvre's forward sensitivities
///    (core/design/exact_gradient.hpp), one sensitivity simulation per manoeuvre for every variable.
/// Other constraints (bandwidth, stability) and the objective are differenced from their own
/// functions: the bandwidth and eigenvalue constraints need only the perturbed linearizations. The
/// objective's gradient comes from the perturbed nonlinear simulations (EffortGradient::kNonlinear;
/// with `full` they are the quickness gradient's own runs) or from the control effort of the
/// perturbed full linearized models (kLinearized: no extra nonlinear simulation), whatever the
/// quickness method.
///
/// Cost accounting (Table 1): each component's CPU time is reported excluding and including the
/// perturbed trim + linearization, which the paper assumes available from the small-amplitude
/// constraints.

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/analysis/reduce.hpp"
#include "core/analysis/transfer_function_fit.hpp"
#include "core/design/exact_gradient.hpp"
#include "core/model/parallel_for.hpp"
#include "core/design/gradient_method.hpp"
#include "core/design/problem.hpp"
#include "core/model/progress.hpp"

namespace rotorhq {

/// Defaults of the low-order accuracy guard (GradientOptions; README "Constraint gradients"): the
/// baseline low-order chart point within 25 % of the full model's in each coordinate; every fit
/// within 6 dB (a factor of two) and 30 deg of the full linearized response over the emphasised
/// band. On the default design and the Fig. 2 path every method passes with room (points within
/// 15 %, fits within 2.8 dB and 7.4 deg). Eq. (7)'s epsilon is reported, not judged: its scale
/// depends on the weighting and the number of points.
inline constexpr double kMaxLowOrderChartPointRelativeError = 0.25;
inline constexpr double kMaxLowOrderFitMagnitudeErrorDb = 6.0;
inline constexpr double kMaxLowOrderFitPhaseErrorDeg = 30.0;

struct GradientOptions {
  double relative_step = 1e-3;        ///< h_i = relative_step |X_i| (the paper's 0.1 %) ...
  double step_floor_fraction = 1e-4;  ///< ... but at least this fraction of the variable's range
  DesignBounds bounds = DesignBounds::Default();
  int fit_points = 60;  ///< frequencies of the low-order fits, log-spaced over the fit band
  TransferFunctionFitOptions fit;  ///< 0.3-20 rad/s, emphasis on 0.3-10 rad/s
  double low_order_dt_s = 0.005;   ///< time step of the low-order simulations
  /// Condensation (ss4, ss10, ss14): a mode of the removed block with |lambda| below this is slow
  /// and held at trim over the manoeuvre; the others are residualized (Eq. (9)). 0.25 1/s: a time
  /// constant longer than the 4 s manoeuvre, below the 0.3 rad/s lower edge of the band where the
  /// quickness is decided (README "Constraint gradients").
  double condensation_slow_below_rad_s = 0.25;
  /// The accuracy guard of every low-order method. The baseline low-order model's chart point
  /// must lie within this relative distance of the full model's in each coordinate (Delta_min and
  /// peak rate / peak attitude change): a model that misses the response it differentiates by more
  /// is a reported method failure, not a gradient.
  double max_chart_point_relative_error = kMaxLowOrderChartPointRelativeError;
  /// The transfer-function fits (baseline and perturbed) must match the full model's frequency
  /// response within these over the emphasised band (0.3-10 rad/s).
  double max_fit_magnitude_error_db = kMaxLowOrderFitMagnitudeErrorDb;
  double max_fit_phase_error_deg = kMaxLowOrderFitPhaseErrorDeg;
  std::array<bool, kNumDesignVariables> skip{};  ///< variables not differentiated (frozen)
  /// Called before each perturbed variable of a gradient with (variables differenced, variables
  /// to difference) of that gradient, and with total 0 inside a full evaluation of a perturbed
  /// design; return false to cancel (the gradient fails with "cancelled").
  Progress progress;
};

/// Finite-difference step of variable i at `design`.
double FiniteDifferenceStep(const Design& design, int variable, const GradientOptions& options);

/// The pilot axis and states of the manoeuvre behind a quickness constraint.
struct QuicknessLeg {
  int input;     ///< kLateral or kLongitudinal
  int attitude;  ///< kPhi or kTheta
  int rate;      ///< kP or kQ
};
/// The leg of the manoeuvre of pilot axis `input` (kLateral or kLongitudinal).
QuicknessLeg ManeuverLeg(int input);
/// The leg of a quickness constraint of DefaultConstraints() (kRollQuickness, kPitchQuickness).
QuicknessLeg LegOf(std::string_view quickness_id);

/// A perturbed design and whatever has been computed for it, so that gradients of several
/// constraints and of the objective share one trim, one linearization and one nonlinear run per
/// manoeuvre.
struct PerturbedDesign {
  int variable = 0;
  double step = 0;  ///< signed step actually taken
  Design design;
  bool trimmed = false;  ///< `trim` was computed (PerturbationSet trims on first use)
  TrimResult trim;
  std::optional<Linearization> linearization;
  double trim_seconds = 0, linearization_seconds = 0;  ///< CPU time
  /// Nonlinear manoeuvre results keyed by pilot axis: chart point (x, y) and control effort.
  struct Nonlinear {
    bool ok = false;
    std::string message;
    hq::ChartPoint point;
    double effort = 0;
    double seconds = 0;
  };
  std::map<int, Nonlinear> nonlinear;
  std::optional<double>
      linear_effort;  ///< control effort of the two manoeuvres on the linearized model
  /// The full evaluation of the perturbed design (ConstraintGradientPath::kFullEvaluation).
  std::optional<Evaluation> evaluation;
};

/// What the gradients will ask of one perturbed design (PerturbationSet::Prefetch).
struct PerturbationNeed {
  int variable = 0;
  int sign = +1;
  bool linearization = false;
  std::vector<int> nonlinear_inputs;  ///< the manoeuvres (kLateral, kLongitudinal) to fly
  bool full_evaluation = false;
};

/// An explicit cache of perturbed designs around one baseline evaluation (a cache
/// is an object the caller owns). Not thread-safe, except that Prefetch spreads its own work over
/// two threads.
class PerturbationSet {
 public:
  PerturbationSet(const Problem& problem, const Evaluation& baseline,
                  const GradientOptions& options);
  /// The design with variable i moved by +h (sign +1) or -h (sign -1); trims on first use,
  /// linearizes when asked. A trim failure is recorded in trim.status.
  PerturbedDesign& Get(int variable, int sign, bool need_linearization);
  /// Computes the perturbed designs of `needs` (the trim, and what each asks for) on two threads,
  /// each design on one, so that Get, NonlinearRun and FullEvaluation then find them: the gradient
  /// columns of every method use both cores. Each design is computed by the same code as on first
  /// use, so the results do not depend on it. The progress callback is not called from the
  /// threads (cancellation is seen when the next design is asked for); their CPU time counts in
  /// WorkerCpuSeconds.
  void Prefetch(const std::vector<PerturbationNeed>& needs);
  /// Nonlinear manoeuvre of axis `input` (kLateral / kLongitudinal) at the perturbed design.
  const PerturbedDesign::Nonlinear& NonlinearRun(PerturbedDesign& p, int input);
  /// The full evaluation of a perturbed design (evaluated on first use, at the problem's condition,
  /// its modes continued from the baseline's).
  const Evaluation& FullEvaluation(PerturbedDesign& p);
  /// Control effort of both manoeuvres simulated on a closed-loop linearization (exact first-order
  /// hold).
  double LinearEffort(const LinearModel& closed_loop) const;
  /// The baseline manoeuvre of axis `input` with its forward sensitivities (GradientMethod::kExact;
  /// flown on first use, along the variables the options do not skip).
  const ManeuverSensitivity& SensitivityRun(int input);
  /// Flies the sensitivity runs of several axes at once, one thread each (instead of one axis at a
  /// time over two threads), so that SensitivityRun then finds them: the optimizer's gradient needs
  /// both manoeuvres' runs.
  void PrefetchSensitivityRuns(const std::vector<int>& inputs);
  /// The exact gradients of the linearization's constraints (GradientMethod::kExact; computed on
  /// first use, with the trim sensitivities of a sensitivity run when one has been flown).
  const LinearizationGradients& ExactLinearization();
  /// CPU time the sensitivity runs spent on threads other than the caller's (the caller's own is in
  /// its ThreadCpuSeconds), for the cost accounting.
  double WorkerCpuSeconds() const { return worker_cpu_seconds_; }
  const Problem& problem() const { return problem_; }
  const Evaluation& baseline() const { return baseline_; }
  const GradientOptions& options() const { return options_; }
  double BaselineLinearEffort();

 private:
  // The slot of a perturbed design, made (design and step set, not trimmed) on first use.
  PerturbedDesign& Slot(int variable, int sign);
  void EnsureTrim(PerturbedDesign& p) const;
  void EnsureLinearization(PerturbedDesign& p) const;
  // The full evaluation of `p`, its progress reported when `report` (not from Prefetch's threads).
  const Evaluation& EvaluateFully(PerturbedDesign& p, bool report);
  const Problem& problem_;
  const Evaluation& baseline_;
  GradientOptions options_;
  std::map<std::pair<int, int>, std::unique_ptr<PerturbedDesign>> cache_;
  std::optional<double> baseline_linear_effort_;
  std::map<int, std::unique_ptr<ManeuverSensitivity>> sensitivity_runs_;
  std::unique_ptr<LinearizationGradients> exact_linearization_;
  double worker_cpu_seconds_ = 0;
};

/// Quality of a low-order fit behind one component.
struct FitQuality {
  FitStatus status = FitStatus::kFailed;
  double epsilon = 0;
  double worst_magnitude_error_db = 0;
  double worst_phase_error_deg = 0;
  double worst_in_band_magnitude_error_db = 0;  ///< over the emphasised band (0.3-10 rad/s)
  double worst_in_band_phase_error_deg = 0;
  int iterations = 0;
};

/// How the baseline low-order model of a quickness gradient compares with the full model: the
/// accuracy guard of every low-order method (GradientOptions::max_*).
struct LowOrderAccuracy {
  hq::ChartPoint full_point;       ///< the full nonlinear model's baseline chart point
  hq::ChartPoint low_order_point;  ///< the baseline low-order model's
  double x_relative_error = 0;     ///< |x_low - x_full| / |x_full| (Delta_min)
  double y_relative_error = 0;     ///< the same for peak rate / peak attitude change
  std::optional<FitQuality> fit;   ///< tf methods: the baseline fit
  /// tf methods: the worst in-band errors over the baseline and every perturbed fit.
  double worst_fit_magnitude_error_db = 0, worst_fit_phase_error_deg = 0;
  bool ok = false;
  std::string reason;  ///< why the guard failed (empty when ok)
};

struct GradientComponent {
  int variable = 0;
  double step = 0;
  double value = 0;       ///< dg/dX_i (g per SI unit of X_i)
  double dx = 0, dy = 0;  ///< dx/dX_i, dy/dX_i of the chart coordinates (SI per SI)
  double method_seconds =
      0;  ///< CPU time of this component excluding the perturbed trim + linearization
  double linearization_seconds = 0;  ///< CPU time of the perturbed trim + linearization it used
  bool ok = false;
  std::string note;               ///< why a component failed, or a warning
  std::optional<FitQuality> fit;  ///< tf methods: the perturbed fit
  /// Seconds including the shared perturbed trim + linearization (for the low-order methods).
  double seconds_including_linearization() const { return method_seconds + linearization_seconds; }
};

struct QuicknessGradient {
  GradientMethod method = GradientMethod::kFull;
  std::string constraint;         ///< the constraint's id
  double g = 0;                   ///< the baseline constraint value (full model)
  hq::ChartPoint point;           ///< baseline chart point (full model)
  hq::BoundaryDistance geometry;  ///< baseline distance and its geometric derivatives
  std::optional<hq::ChartPoint>
      low_order_point;  ///< the baseline low-order model's own chart point
  std::optional<FitQuality> baseline_fit;
  std::string low_order_description;         ///< e.g. the fitted transfer function
  std::optional<LowOrderAccuracy> accuracy;  ///< low-order methods: the guard's figures
  double baseline_seconds = 0;  ///< CPU time of the baseline low-order model (fit + simulation)
  std::vector<GradientComponent> components;  ///< one per non-skipped variable, in design order
  bool ok = false;
  std::string message;
  /// A low-order method failed (its model, a fit, or the accuracy guard): the optimizer then uses
  /// the full gradient for this constraint. False for cancellation and for failures of `full`.
  bool low_order_failed = false;
};

/// The gradient by `method` of the quickness constraint `id` of the set's problem (a definition
/// with ConstraintGradientPath::kQuickness, e.g. kRollQuickness); throws std::invalid_argument for
/// another.
QuicknessGradient QuicknessConstraintGradient(PerturbationSet& set, std::string_view id,
                                              GradientMethod method);

/// The exact method's gradient of a quickness constraint along `leg` (core/design/exact_gradient.hpp):
/// every component from the set's sensitivity run of the manoeuvre, composed with the baseline
/// geometry already in `g` (constraint, g, point, geometry), its CPU time shared equally.
QuicknessGradient ExactQuicknessGradient(PerturbationSet& set, const QuicknessLeg& leg,
                                         QuicknessGradient g);

/// The exact row of a quickness chart constraint whose gradient path is not kQuickness (the yaw
/// quickness: a pedal pulse, kFullEvaluation): the set's sensitivity run of its axis's manoeuvre,
/// the chart point's derivatives (QuicknessDerivatives) composed with the Level 1 boundary's
/// dg/dx, dg/dy at the baseline point. False with `message` when it has none (not a quickness chart
/// constraint, or the run or its quickness terms failed); an undefined baseline point gives a zero
/// row, as differences do.
bool ExactQuicknessChartRow(PerturbationSet& set, const ConstraintDefinition& d,
                            std::array<double, kNumDesignVariables>& row, std::string& message);

/// The chart point of a low-order/condensed model's response to the manoeuvre input, and how it was
/// made.
struct LowOrderPoint {
  bool ok = false;
  std::string message;
  hq::ChartPoint point;
  std::optional<FitQuality> fit;
  std::optional<LowOrderTransferFunction> transfer_function;
  /// Condensation methods: the slow/fast split radius used (0: nothing held at trim) and a summary,
  /// e.g. "4 aircraft states + 5-state command model; 2 slow modes held at trim, 22 residualized".
  double split_radius_rad_s = 0;
  std::string description;
};

/// A condensation method's reduced model of the (heading-free) closed loop.
struct CondensedClosedLoop {
  LinearModel model;             ///< inputs: the four pilot inputs; outputs: the rows asked for
  int aircraft_states = 0;       ///< the states of Eq. (11) kept
  int command_model_states = 0;  ///< ss4: the pilot-driven command-model states kept exactly
  TwoTimeScaleCondensation condensation;  ///< split radius, slow eigenvalues held at trim
  std::string description;
};

/// Condenses the closed loop for `method` (ss4, ss10, ss14), keeping output rows `outputs` of the
/// closed loop's C and D. The kept states are those of Eq. (11); ss4 also keeps the command-model
/// states that only the pilot drives (their rows of A involve no aircraft state), exactly, as the
/// input filter they are: condensing them would remove the model-following feed-forward. Of the
/// removed states the slow modes (|lambda| below `split_radius_rad_s`) are held at trim and the
/// others residualized (CondenseTwoTimeScale); pass SlowModeSplitRadius's value for the baseline
/// and the same value for its perturbed designs. Throws std::invalid_argument as Condense does.
CondensedClosedLoop CondenseClosedLoop(const LinearModel& closed_loop, GradientMethod method,
                                       const std::vector<int>& outputs, double split_radius_rad_s);
/// The split radius CondenseClosedLoop should use for this closed loop (the baseline's).
double CondensationSplitRadius(const LinearModel& closed_loop, GradientMethod method,
                               double slow_below_rad_s);

/// The low-order model of `method` (not full/full-central) for the manoeuvre behind `leg`: the
/// transfer-function fit of the attitude response (a state-space model with input 0 and outputs
/// attitude, rate) or the condensation of the closed loop (input leg.input; outputs attitude, rate,
/// then the closed loop's output rows `extra_outputs`). `baseline` as for LowOrderChartPoint. A fit
/// that is not usable, an unstable model and a model that cannot be formed (CondenseClosedLoop's
/// std::invalid_argument) are failures: ok false, `message` says why.
struct LowOrderModel {
  bool ok = false;
  std::string message;
  LinearModel model;
  int input = 0;  ///< the model's input the manoeuvre drives
  std::optional<FitQuality> fit;
  std::optional<LowOrderTransferFunction> transfer_function;
  double split_radius_rad_s = 0;  ///< condensations: the slow/fast split radius used
  std::string description;
};
LowOrderModel BuildLowOrderModel(const LinearModel& closed_loop, GradientMethod method,
                                 const QuicknessLeg& leg, const GradientOptions& options,
                                 const LowOrderPoint* baseline,
                                 const std::vector<int>& extra_outputs = {});

/// The low-order model of `method` (not full/full-central) built from a closed-loop linearization,
/// and its chart point for the manoeuvre behind `leg`. For a perturbed design, `baseline` is the
/// baseline's result: its fit seeds the transfer-function fit and its split radius is reused by the
/// condensation (so both models hold the same modes at trim); nullptr for the baseline itself.
LowOrderPoint LowOrderChartPoint(const LinearModel& closed_loop, GradientMethod method,
                                 const QuicknessLeg& leg, const Problem& problem,
                                 const GradientOptions& options, const LowOrderPoint* baseline);

/// The accuracy guard: compares the baseline low-order point `low` with the full model's `full`
/// and, for fits, the fit qualities `fits` (baseline first) against the thresholds of `options`.
LowOrderAccuracy JudgeLowOrderAccuracy(const hq::ChartPoint& full, const LowOrderPoint& low,
                                       const std::vector<FitQuality>& fits,
                                       const GradientOptions& options);

/// The single-input single-output part of `model` that input `input` can reach (states never
/// excited by that input are dropped; the response of `output` is unchanged). Used to make the
/// fits' frequency responses cheaper.
LinearModel ReachableFrom(const LinearModel& model, int input, int output);

/// States kept by the condensation methods (paper Eq. (11)): ss14 = p q phi theta x_c(1..6)
/// beta1c_dot beta1s_dot beta1c beta1s; ss10 = without the flap states; ss4 = without the FCS
/// states too.
std::vector<int> CondensationStates(GradientMethod method);

/// The closed-loop model with the absolute heading removed: nothing in the model depends on psi
/// except through the heading-hold error psi_m - psi, so x_c(5) becomes that error and psi is
/// dropped (otherwise condensing both would make A_CC singular). Returns the model (33 states) and,
/// for each remaining state, its index in the original state table.
std::pair<LinearModel, std::vector<int>> HeadingFreeModel(const LinearModel& closed_loop);

/// Gradients of every constraint and of the objective at the baseline, as the optimizer needs them.
struct ProblemGradient {
  /// [constraint][variable], constraints in the problem's registry order.
  std::vector<std::array<double, kNumDesignVariables>> constraints;
  std::array<double, kNumDesignVariables> control_effort{};  ///< dJ/dX
  /// Of Evaluation::objective() (PhaseObjectiveGradient at the baseline's own phase).
  std::array<double, kNumDesignVariables> objective{};
  std::vector<QuicknessGradient> quickness;  ///< the two quickness gradients used
  /// Quickness constraints whose low-order gradient failed (its guard or its model) and whose full
  /// gradient was used instead, with the reason.
  std::vector<GradientFallback> fallbacks;
  /// How each constraint's row was obtained (registry order): a quickness method's name, "exact"
  /// for the exact linearization's rows, "linearization differences" or "evaluation differences"
  /// for the perturbed designs'; empty for a row the optimization does not use.
  std::vector<std::string> methods;
  double seconds = 0;                ///< wall time
  double cpu_seconds = 0;  ///< CPU time of the calling thread and the threads it started, all of it
  double quickness_cpu_seconds = 0;  ///< of which the two quickness gradients
  double worker_cpu_seconds = 0;     ///< of cpu_seconds, on the threads it started
  bool ok = false;
  std::string message;
};

/// The gradient of `phase`'s objective at `ev` from the constraint and effort rows of `pg`: the
/// sum of the violated hard (kFeasibility) or soft (kSoft) constraints' rows, or dJ/dX plus
/// `objective_weight` times the objective-class rows (kObjective).
std::array<double, kNumDesignVariables> PhaseObjectiveGradient(const ProblemGradient& pg,
                                                               const Evaluation& ev,
                                                               ObjectivePhase phase,
                                                               double objective_weight);

/// All gradients, each constraint of the registry by its ConstraintGradientPath: quickness by the
/// method of its axis (roll_method for kLateral, pitch_method for kLongitudinal), bandwidth through
/// its chart geometry, the linearization-based ones re-evaluated on the perturbed linearizations,
/// any other by finite differences of the full evaluation; the objective's from `effort`. A
/// quickness constraint whose low-order gradient fails (QuicknessGradient::low_order_failed) gets
/// the full gradient instead, listed in `fallbacks`. With kExact on both axes the linearization's
/// constraints take their exact rows (ExactLinearizationGradients; one that has none is differenced
/// and listed in `fallbacks`), so that no perturbed design is trimmed unless a constraint of
/// another path is optimized; an exact quickness gradient that fails falls back to full.
/// How ComputeProblemGradient differentiates constraint `d` with these quickness methods, as a
/// short label (the workbench's grad column): the axis's method for the roll and pitch quickness;
/// "exact" for the linearization's constraints and the yaw quickness when both methods are kExact;
/// else "fd" (finite differences of the perturbed designs). A fallback at run time is the
/// record's, not this label's.
std::string_view PlannedGradientLabel(const ConstraintDefinition& d, GradientMethod roll_method,
                                      GradientMethod pitch_method);

ProblemGradient ComputeProblemGradient(PerturbationSet& set, GradientMethod roll_method,
                                       GradientMethod pitch_method,
                                       EffortGradient effort = EffortGradient::kNonlinear);

/// The variables a gradient differences (those the options do not skip): its progress total.
int DifferencedVariables(const GradientOptions& o);
/// The sign of variable i's one-sided step: +1, or -1 where +h would leave the bounds.
int ForwardSign(const PerturbationSet& set, int i);

/// Gradient of constraint `id` (any path but kQuickness, which throws std::invalid_argument) by
/// finite differences as ComputeProblemGradient makes it. `message` receives the reason when a
/// perturbed design fails (the failed components are zero).
std::array<double, kNumDesignVariables> ConstraintGradientByFiniteDifferences(
    PerturbationSet& set, std::string_view id, std::string* message = nullptr);

}  // namespace rotorhq
