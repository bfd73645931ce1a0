#pragma once
/// \file
/// Trade studies around a design: which points a study evaluates and what one point gives.
///   grid        a full-factorial grid over 1-3 design variables (ranges and counts)
///   lhs         a Latin hypercube of `points` designs over chosen design variables
///   montecarlo  `points` draws of model parameters (inertias, Lock number, hinge offset, mass) and
///               of design variables (the FCS gains' tolerances) from named distributions
///   multistart  `points` optimizations, each started from a Latin-hypercube design
/// A study is a pure function of its description, the session's design, aircraft and problem: every
/// point is drawn from the description's fixed seed by its index alone (a deterministic generator,
/// not the standard library's implementation-defined distributions), so any process, thread or
/// MPI rank computes the same row for the same index. File formats (the study's CSV, its session
/// entry) are in sessions/study_file.hpp; the scheduling over threads and ranks in src/.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/design/design.hpp"
#include "core/design/problem.hpp"
#include "core/model/aircraft.hpp"
#include "core/optimize/settings.hpp"

namespace rotorhq {

enum class StudyKind { kGrid, kLhs, kMonteCarlo, kMultistart };
std::string_view ToString(StudyKind kind);
std::optional<StudyKind> ParseStudyKind(std::string_view text);

/// A design variable a grid, hypercube or multi-start varies, in its SI unit (DesignTable()).
struct StudyVariable {
  std::string name;  ///< DesignTable() name, e.g. "k_beta"
  double lower = 0;
  double upper = 0;
  int count = 0;  ///< grid points along it (grid only; >= 2)
  bool operator==(const StudyVariable&) const = default;
};

enum class Distribution { kNormal, kUniform };
std::string_view ToString(Distribution d);
std::optional<Distribution> ParseDistribution(std::string_view text);

/// An uncertain quantity of a Monte Carlo study: normal(a = mean, b = standard deviation) or
/// uniform(a = lower, b = upper), in the quantity's unit (UncertainQuantities()).
struct StudyParameter {
  std::string name;  ///< an UncertainQuantities() name or a DesignTable() name
  Distribution distribution = Distribution::kNormal;
  double a = 0;
  double b = 0;
  bool operator==(const StudyParameter&) const = default;
};

/// The description of a study (what the session's "studies" list keeps).
struct StudySpec {
  std::string name;
  StudyKind kind = StudyKind::kGrid;
  std::vector<StudyVariable> variables;    ///< grid, lhs, multistart
  std::vector<StudyParameter> parameters;  ///< montecarlo
  int points = 0;                          ///< lhs, montecarlo, multistart (the grid's is the product)
  std::uint64_t seed = 1;                  ///< lhs, montecarlo, multistart
  int max_iterations = 15;                 ///< multistart: of each optimization
  std::string csv;                         ///< where the rows go (relative to the session's folder)
  bool operator==(const StudySpec&) const = default;
};

/// Largest number of points a study may have (the end of a run sorts its rows in memory and the
/// summary reads them all: README "Trade studies").
inline constexpr long long kMaxStudyPoints = 1'000'000;
/// Largest magnitude of a study's numbers (ranges, distributions), what session files accept.
inline constexpr double kMaxStudyMagnitude = 1e9;

/// A model quantity a Monte Carlo study can draw, read from and written to an Aircraft.
struct UncertainQuantity {
  std::string_view name;  ///< e.g. "lock_number"
  std::string_view unit;
  std::string_view description;
  double (*get)(const Aircraft&);
  void (*set)(Aircraft&, double);
};
/// ixx, iyy, izz, ixz (the whole aircraft's inertias), gross_mass, lock_number (gamma = rho a c
/// R^4 / I_b, set through the blade inertia I_b, which also moves the blade frequencies),
/// blade_inertia, hinge_offset (e/R).
const std::vector<UncertainQuantity>& UncertainQuantities();
const UncertainQuantity* FindUncertainQuantity(std::string_view name);

/// Throws std::invalid_argument with one sentence naming the first problem (the JSON-like path
/// within the study, e.g. "variables[1].count: must be at least 2"): unknown kind-specific fields
/// missing, unknown variable or quantity, a range outside `bounds`, lower >= upper, too many
/// points, a duplicated name, a non-finite number.
void ValidateStudy(const StudySpec& spec, const DesignBounds& bounds);
/// The same, the ranges not checked against any bounds when `bounds` is null (a session file's
/// study is checked for its form when read; against the bounds when it is run).
void ValidateStudy(const StudySpec& spec, const DesignBounds* bounds);

/// Number of points of a valid study.
long long StudyPointCount(const StudySpec& spec);

/// What varies, one column each: the variables' names (grid, lhs, multistart) or the parameters'
/// (montecarlo).
std::vector<std::string> StudyInputNames(const StudySpec& spec);

/// The points of a valid study, drawn once: inputs(i) is point i's values of StudyInputNames().
class StudyPlan {
 public:
  /// Throws std::invalid_argument for a study ValidateStudy rejects.
  StudyPlan(StudySpec spec, const DesignBounds& bounds);
  const StudySpec& spec() const { return spec_; }
  long long size() const { return size_; }
  std::vector<double> Inputs(long long index) const;
  /// The design and aircraft of point `index`, from the session's.
  void Apply(long long index, Design& design, Aircraft& aircraft) const;

 private:
  StudySpec spec_;
  long long size_ = 0;
  std::vector<double> drawn_;  // size_ x inputs, row-major (lhs, montecarlo, multistart)
};

/// One evaluated point. status "ok" (evaluated), "invalid" (a drawn model or design the model
/// cannot use, message says which), or the evaluation's failure (ToString(EvaluationStatus)); for
/// multi-start the optimizer's status (ToString(OptimizerStatus)).
struct StudyRow {
  long long index = 0;
  std::vector<double> inputs;
  std::string status;
  bool evaluated = false;  ///< the constraints below are filled in
  bool feasible = false;
  /// The design's Level: the worst of the optimized (hard, soft, objective) criteria graded in
  /// Levels; nullopt when one of them has no Level here, or none is graded.
  std::optional<int> level;
  double objective = 0;       ///< J plus the weighted objective-class g (Evaluation::goal())
  double control_effort = 0;
  double violation = 0;
  std::vector<std::optional<double>> g;        ///< per constraint of the problem, in order
  std::vector<std::optional<int>> levels;      ///< per constraint (nullopt: no Level)
  bool multistart = false;                     ///< the row has the multi-start columns
  int iterations = 0;                          ///< multistart
  std::optional<Design> final_design;          ///< multistart
  std::string message;
};

/// Evaluates point `index` of `plan`: the problem's aircraft and `design` with the point applied.
/// Multi-start runs an optimizer from the point with `optimizer` (its max_iterations replaced by
/// the study's) within `bounds` (a whole optimization: a stop waits for it). Never throws for a
/// bad point (status).
StudyRow RunStudyPoint(const Problem& problem, const Design& design, const DesignBounds& bounds,
                       const OptimizerSettings& optimizer, const StudyPlan& plan,
                       long long index);

/// The CSV header of a study (one line, no newline): index, the inputs, status, feasible, level,
/// objective, control_effort_deg2_s, violation, "g:<constraint>" and "level:<constraint>" for each
/// constraint of `problem`, for multi-start "iterations" and "final:<variable>" for each design
/// variable, and message.
std::string StudyCsvHeader(const StudySpec& spec, const Problem& problem);
/// A row as one CSV line (no newline). Numbers in the shortest form that reads back to the same
/// double; an unknown value is an empty field; text fields are quoted when they need it.
std::string StudyCsvLine(const StudyRow& row);
/// The fields of one CSV line (quoted fields unquoted), or nullopt for a line that is not
/// well-formed CSV (an unterminated quote: a torn last line).
std::optional<std::vector<std::string>> SplitCsvLine(std::string_view line);
/// The text StudyCsvLine writes for a number (shortest round-trip form).
std::string FormatStudyNumber(double v);

}  // namespace rotorhq
