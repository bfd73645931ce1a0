#pragma once
/// \file
/// The constraint registry: every constraint of a design problem is one ConstraintDefinition
/// (stable id, kind, chart, gradient path, evaluation function) in the ConstraintRegistry the
/// Problem carries. Evaluation, gradients and the optimizer iterate over the registry; code that
/// needs one of the paper's constraints finds it by id. The model is Drake's MathematicalProgram,
/// whose AddConstraint returns a Binding<Constraint>: a constraint is an object, not a slot of an
/// ordinal enum.

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace rotorhq {

struct Problem;
struct Evaluation;
struct ChartEvaluation;

/// What a constraint is to the optimization (CONDUIT's specification classes). The optimizer's
/// phases follow them (core/optimize/optimizer.hpp): the hard constraints first, then the soft
/// ones, then the objectives.
enum class ConstraintClass {
  kHard,       ///< g <= 0 is required: it counts in feasibility and the optimizer constrains it
  kSoft,       ///< brought to g <= 0 once the hard ones hold, then kept there (when it can be met)
  kObjective,  ///< g is minimized with the control effort once the hard and soft ones hold
  kCheckOnly,  ///< evaluated and shown, never optimized: feasibility does not count it
};

/// "hard", "soft", "objective", "check-only".
std::string_view ToString(ConstraintClass c);
/// The class named `text` ("hard", "soft", "objective", "check-only"; "check" and "check only"
/// are read as check-only), or std::nullopt.
std::optional<ConstraintClass> ParseConstraintClass(std::string_view text);

/// Every class, in the order the workbench cycles through them.
inline constexpr ConstraintClass kConstraintClasses[] = {
    ConstraintClass::kHard, ConstraintClass::kSoft, ConstraintClass::kObjective,
    ConstraintClass::kCheckOnly};

/// The largest design margin (CONDUIT's range: 0 to 50 % of the Level 1-2 width).
inline constexpr double kMaxDesignMargin = 0.5;

/// Classes by constraint id.
using ConstraintClasses = std::map<std::string, ConstraintClass, std::less<>>;

/// Charts, margins and classes of the constraints.
struct ConstraintSettings {
  std::string roll_quickness_chart = "roll-quickness-tat";
  std::string pitch_quickness_chart = "pitch-quickness-tat";
  std::string roll_bandwidth_chart = "roll-bandwidth-tat";
  std::string pitch_bandwidth_chart = "pitch-bandwidth-tat";
  std::string yaw_quickness_chart = "yaw-quickness-tat";
  std::string yaw_bandwidth_chart = "yaw-bandwidth-tat";
  /// Rotor modes: Re(lambda) <= -rotor_stability_margin_per_s (g = Re(lambda) + margin, 1/s).
  double rotor_stability_margin_per_s = 0.05;
  /// Every other closed-loop mode (except the exactly known command-model poles):
  /// Re(lambda) <= -closed_loop_margin_per_s.
  double closed_loop_margin_per_s = 0.0;
  /// Classes that differ from the definitions' defaults (ConstraintDefinition::default_class), by
  /// constraint id: e.g. {"yaw bandwidth": kHard} makes a checked-only criterion a constraint.
  ConstraintClasses classes;
  /// Constraints switched off, by id: not evaluated, not shown as a result, never optimized (the
  /// manoeuvre only they need is not flown).
  std::set<std::string, std::less<>> off;
  /// CONDUIT's design margin m, 0..kMaxDesignMargin: every constraint's Level 1 boundary moves into
  /// the Level 1 region by m of the Level 1-2 width (charts, heave, coupling, attitude hold: in
  /// their normalized units), and the eigenvalue constraints' required stability margins are
  /// multiplied by 1 + m. See ConstraintValue::boundary_value.
  double design_margin = 0.0;
  /// Weight of the objective-class constraints' g against the control effort in the objective
  /// phase: objective = J + objective_weight * sum of their g (deg^2 s per unit of g).
  double objective_weight = 10.0;
  /// Throws std::invalid_argument for a margin or weight out of range. (That `classes` and `off`
  /// name registered ids is the problem's check: FindUnknownClass.)
  void Validate() const;
};

enum class ConstraintKind {
  kQuickness,
  kBandwidth,
  kRotorStability,
  kClosedLoopStability,
  kAttitudeHold,
  kHeave,     ///< the height response to collective (equivalent first-order fit)
  kCoupling,  ///< inter-axis coupling of an attitude manoeuvre
  kCustom,    ///< any other g(design): a definition added to the registry outside the paper's set
};

/// One constraint's value at one design.
struct ConstraintValue {
  std::string name;  ///< the definition's id
  ConstraintKind kind = ConstraintKind::kQuickness;
  /// g; g <= 0 is feasible. For an unknown constraint (known == false) a finite best guess that
  /// must not be read as a result: the least stable mode carrying any of the group's content.
  double value = 0;
  /// False when the constraint cannot be evaluated at this design (a rotor group whose mode cannot
  /// be identified): it is then never feasible, and `detail` says why.
  bool known = true;
  bool feasible = false;
  bool enforced = true;  ///< a hard constraint of the optimization; false: reported (checked) only
  ConstraintClass cls = ConstraintClass::kHard;  ///< the class in force
  bool on = true;  ///< false: switched off (ConstraintSettings::off), not evaluated, known false
  /// g to the real Level 1 boundary (`value` is to the boundary the design margin moved; equal
  /// when the margin is 0), in the same units.
  double boundary_value = 0;
  /// CONDUIT's normalized g to the real Level 1 boundary: 0 on the Level 1/2 boundary, 1 on the
  /// Level 2/3 one (charts: along the perpendicular; heave, coupling: per limit). std::nullopt for
  /// the eigenvalue constraints (whose margin is a multiplier) and custom ones.
  std::optional<double> normalized;
  /// How much `value` moves per unit of design margin (value = boundary_value + m * margin_unit):
  /// charts the local Level 1-2 width (scaled chart units), heave, coupling and attitude hold 1
  /// (their g is normalized), eigenvalue constraints their required stability margin (1/s).
  double margin_unit = 0;
  /// How margin_unit was found when not as defined (a chart's Level 1-2 width by the nearest
  /// distance, or 1 where the boundaries touch); EvaluateConstraint appends it to `detail` when the
  /// problem has a design margin.
  std::string margin_note;
  std::optional<int> level;  ///< ADS-33 level (chart, heave and coupling criteria)
  std::string chart_id;      ///< for chart constraints
  std::string detail;        ///< e.g. the mode's eigenvalue, or why a metric is undefined
};

/// How ComputeProblemGradient obtains a constraint's gradient.
enum class ConstraintGradientPath {
  /// The GradientMethod selected for the constraint's axis (QuicknessConstraintGradient), with the
  /// full gradient as the fallback when a low-order method fails.
  kQuickness,
  /// The chart coordinates of the perturbed linearizations' bandwidth, differenced and composed
  /// with the baseline distance's geometry (Eq. (4)'s form).
  kBandwidthChart,
  /// The evaluation function reads only products of the closed-loop linearization (its modes and
  /// attitude holds): it is re-evaluated on the perturbed design's linearization and differenced.
  kLinearization,
  /// One-sided finite difference of the full evaluation (trim, linearization, both manoeuvres) at
  /// the perturbed design: the path of any definition without a cheaper one.
  kFullEvaluation,
};

/// Simulations beyond the roll and pitch manoeuvres that a definition reads (bit flags of
/// ConstraintDefinition::manoeuvres); Evaluate runs one only when a definition needs it.
enum ExtraManoeuvre : unsigned {
  kYawPulse = 1u << 0,        ///< the pedal pulse (yaw quickness)
  kCollectiveStep = 1u << 1,  ///< the collective step (height response)
};

/// One constraint g(design) <= 0 of a problem.
struct ConstraintDefinition {
  std::string id;  ///< stable and unique, e.g. "roll quickness"; what records and files store
  ConstraintKind kind = ConstraintKind::kCustom;
  /// Chart constraints: the ConstraintSettings member naming the chart; nullptr otherwise.
  std::string ConstraintSettings::*chart_setting = nullptr;
  /// Chart constraints: that member's key in session files and messages, e.g.
  /// "roll_quickness_chart".
  std::string_view chart_setting_key;
  /// Chart constraints: the Evaluation member holding the design's point on that chart.
  ChartEvaluation Evaluation::*chart_evaluation = nullptr;
  /// The pilot axis (kLateral, kLongitudinal, kPedal, kCollective) of a quickness, bandwidth,
  /// attitude-hold, coupling or heave constraint; -1 for none.
  int axis = -1;
  ConstraintGradientPath gradient = ConstraintGradientPath::kFullEvaluation;
  /// Hard for the paper's constraints, check-only for the criteria beyond them; a problem's
  /// ConstraintSettings::classes may change it.
  ConstraintClass default_class = ConstraintClass::kHard;
  unsigned manoeuvres = 0;  ///< ExtraManoeuvre flags: what Evaluate must simulate for it
  /// g from the stages an evaluation shares between its constraints (trim, linearization, modes,
  /// manoeuvres, bandwidths, chart points), called once Evaluate has computed them (status kOk).
  /// Evaluate sets the result's name and kind from the definition.
  std::function<ConstraintValue(const Problem&, const Evaluation&)> evaluate;
};

/// The constraints of a problem, in the order evaluations list their values.
class ConstraintRegistry {
 public:
  /// Appends `definition`; throws std::invalid_argument for an empty or repeated id, a missing
  /// evaluation function, or a quickness/bandwidth path without its axis and chart point.
  ConstraintRegistry& Add(ConstraintDefinition definition);
  std::size_t size() const { return definitions_.size(); }
  bool empty() const { return definitions_.empty(); }
  const ConstraintDefinition& operator[](std::size_t i) const { return definitions_[i]; }
  std::vector<ConstraintDefinition>::const_iterator begin() const { return definitions_.begin(); }
  std::vector<ConstraintDefinition>::const_iterator end() const { return definitions_.end(); }
  /// The definition with `id`, or nullptr.
  const ConstraintDefinition* Find(std::string_view id) const;
  /// The position of `id`; throws std::invalid_argument naming the id when it is not registered.
  std::size_t IndexOf(std::string_view id) const;

 private:
  std::vector<ConstraintDefinition> definitions_;
};

/// Ids of the paper's constraints (DefaultConstraints()).
inline constexpr std::string_view kRollQuickness = "roll quickness";
inline constexpr std::string_view kPitchQuickness = "pitch quickness";
inline constexpr std::string_view kRollBandwidth = "roll bandwidth";
inline constexpr std::string_view kPitchBandwidth = "pitch bandwidth";
inline constexpr std::string_view kFlapCollectiveStability = "flap collective stability";
inline constexpr std::string_view kFlapRegressiveStability = "flap regressive stability";
inline constexpr std::string_view kFlapProgressiveStability = "flap progressive stability";
inline constexpr std::string_view kFlapDifferentialStability = "flap differential stability";
inline constexpr std::string_view kLagCollectiveStability = "lag collective stability";
inline constexpr std::string_view kLagRegressiveStability = "lag regressive stability";
inline constexpr std::string_view kLagProgressiveStability = "lag progressive stability";
inline constexpr std::string_view kLagDifferentialStability = "lag differential stability";
inline constexpr std::string_view kClosedLoopStability = "closed-loop stability";
inline constexpr std::string_view kRollAttitudeHold = "roll attitude hold";
inline constexpr std::string_view kPitchAttitudeHold = "pitch attitude hold";
/// Ids of the criteria beyond the paper's (StandardConstraints(); checked only by default).
inline constexpr std::string_view kYawQuickness = "yaw quickness";
inline constexpr std::string_view kYawBandwidth = "yaw bandwidth";
inline constexpr std::string_view kHeaveResponse = "heave response";
inline constexpr std::string_view kPitchDueToRoll = "pitch due to roll coupling";
inline constexpr std::string_view kRollDueToPitch = "roll due to pitch coupling";

/// The paper's constraint set: roll and pitch quickness (nonlinear manoeuvres), roll and pitch
/// bandwidth / phase delay, the eight rotor-group stabilities, closed-loop stability, roll and
/// pitch attitude hold. Their charts and margins are read from the problem's ConstraintSettings
/// when evaluated.
ConstraintRegistry DefaultConstraints();

/// The ids of DefaultConstraints(), in order.
const std::vector<std::string_view>& ConstraintNames();

/// The paper's set followed by the criteria beyond it, checked only by default: yaw quickness (a
/// pedal pulse) and yaw bandwidth / phase delay, the height response to collective, and pitch due
/// to roll and roll due to pitch coupling (from the roll and pitch manoeuvres). What the commands,
/// the workbench and sessions use; DefaultConstraints() remains the paper's problem.
ConstraintRegistry StandardConstraints();

/// The ids of StandardConstraints(), in order.
const std::vector<std::string_view>& StandardConstraintNames();

/// The class of `definition` in a problem with `settings`: its entry in settings.classes, else its
/// default.
ConstraintClass ClassOf(const ConstraintDefinition& definition, const ConstraintSettings& settings);

/// True when `definition` is a hard constraint of `problem` (ClassOf) and on.
bool IsHard(const Problem& problem, const ConstraintDefinition& definition);

/// True when the optimization differentiates `definition`: on, and hard, soft or objective.
bool IsOptimized(const Problem& problem, const ConstraintDefinition& definition);

/// True when `definition` is on in `settings`.
bool IsOn(const ConstraintDefinition& definition, const ConstraintSettings& settings);

/// The first id of settings.classes that `constraints` does not register, or std::nullopt.
std::optional<std::string> FindUnknownClass(const ConstraintRegistry& constraints,
                                            const ConstraintSettings& settings);
/// The first id of settings.off that `constraints` does not register, or std::nullopt.
std::optional<std::string> FindUnknownOff(const ConstraintRegistry& constraints,
                                          const ConstraintSettings& settings);

/// The chart id a chart constraint uses under `settings` ("" for a constraint without a chart).
std::string ChartIdOf(const ConstraintDefinition& definition, const ConstraintSettings& settings);

}  // namespace rotorhq
