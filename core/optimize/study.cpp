#include "core/optimize/study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>
#include <set>
#include <stdexcept>

#include "core/optimize/optimizer.hpp"

namespace rotorhq {

namespace {

constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument(fmt::format("{}: {}.", where, what));
}

// SplitMix64 (Steele, Lea & Flood 2014): a fixed, portable mixing function, so that every process
// draws the same numbers for the same (seed, index, draw).
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// A uniform number in (0, 1) that depends only on (seed, stream, index, draw).
double Uniform01(std::uint64_t seed, std::uint64_t stream, std::uint64_t index, std::uint64_t draw) {
  const std::uint64_t x = Mix(Mix(Mix(seed ^ (stream * 0xD1B54A32D192ED03ULL)) + index) + draw);
  return (static_cast<double>(x >> 11) + 0.5) * 0x1.0p-53;
}

// An integer in [0, n) (n > 0) from a uniform number.
std::uint64_t Below(std::uint64_t n, double u) {
  return std::min<std::uint64_t>(n - 1, static_cast<std::uint64_t>(u * static_cast<double>(n)));
}

double Chord(const RotorParameters& r) { return r.solidity * kPi * r.radius_m / r.num_blades; }

double LockNumber(const Aircraft& a) {
  const RotorParameters& r = a.rotor;
  return a.environment.air_density_kg_m3 * r.lift_slope_per_rad * Chord(r) *
         std::pow(r.radius_m, 4) / r.blade_inertia_kg_m2;
}

void SetLockNumber(Aircraft& a, double gamma) {
  const RotorParameters& r = a.rotor;
  a.rotor.blade_inertia_kg_m2 = a.environment.air_density_kg_m3 * r.lift_slope_per_rad *
                                Chord(r) * std::pow(r.radius_m, 4) / gamma;
}

// "a, b, c": the names of a table's entries, for messages.
template <class Table>
std::string Names(const Table& table) {
  std::string s;
  for (const auto& entry : table) {
    if (!s.empty()) s += ", ";
    s += entry.name;
  }
  return s;
}
std::string DesignNames() { return Names(DesignTable()); }
std::string QuantityNames() { return Names(UncertainQuantities()); }

bool UsesVariables(StudyKind k) { return k != StudyKind::kMonteCarlo; }
bool UsesPointCount(StudyKind k) { return k != StudyKind::kGrid; }

}  // namespace

std::string_view ToString(StudyKind kind) {
  switch (kind) {
    case StudyKind::kGrid: return "grid";
    case StudyKind::kLhs: return "lhs";
    case StudyKind::kMonteCarlo: return "montecarlo";
    case StudyKind::kMultistart: return "multistart";
  }
  return "grid";
}

std::optional<StudyKind> ParseStudyKind(std::string_view text) {
  for (StudyKind k :
       {StudyKind::kGrid, StudyKind::kLhs, StudyKind::kMonteCarlo, StudyKind::kMultistart}) {
    if (text == ToString(k)) return k;
  }
  return std::nullopt;
}

std::string_view ToString(Distribution d) { return d == Distribution::kNormal ? "normal" : "uniform"; }

std::optional<Distribution> ParseDistribution(std::string_view text) {
  if (text == "normal") return Distribution::kNormal;
  if (text == "uniform") return Distribution::kUniform;
  return std::nullopt;
}

namespace {

// A quantity that is one member `member` of the aircraft's part `part`.
template <auto part, auto member>
UncertainQuantity Member(std::string_view name, std::string_view unit, std::string_view what) {
  return {name, unit, what, [](const Aircraft& a) { return (a.*part).*member; },
          [](Aircraft& a, double v) { (a.*part).*member = v; }};
}
using F = FuselageParameters;
using R = RotorParameters;
constexpr auto kFuselage = &Aircraft::fuselage;
constexpr auto kRotor = &Aircraft::rotor;

}  // namespace

const std::vector<UncertainQuantity>& UncertainQuantities() {
  static const std::vector<UncertainQuantity> table = {
      Member<kFuselage, &F::ixx_kg_m2>("ixx", "kg·m²", "roll inertia of the whole aircraft"),
      Member<kFuselage, &F::iyy_kg_m2>("iyy", "kg·m²", "pitch inertia of the whole aircraft"),
      Member<kFuselage, &F::izz_kg_m2>("izz", "kg·m²", "yaw inertia of the whole aircraft"),
      Member<kFuselage, &F::ixz_kg_m2>("ixz", "kg·m²", "roll-yaw product of inertia"),
      Member<kFuselage, &F::gross_mass_kg>("gross_mass", "kg", "gross mass"),
      {"lock_number", "-", "Lock number rho a c R^4 / I_b (through the blade inertia)", &LockNumber,
       &SetLockNumber},
      Member<kRotor, &R::blade_inertia_kg_m2>("blade_inertia", "kg·m²", "blade inertia about the hinge"),
      Member<kRotor, &R::hinge_offset_ratio>("hinge_offset", "-", "hinge offset e/R"),
  };
  return table;
}

const UncertainQuantity* FindUncertainQuantity(std::string_view name) {
  for (const auto& q : UncertainQuantities()) {
    if (q.name == name) return &q;
  }
  return nullptr;
}

void ValidateStudy(const StudySpec& spec, const DesignBounds& bounds) { ValidateStudy(spec, &bounds); }

void ValidateStudy(const StudySpec& spec, const DesignBounds* bounds) {
  auto number = [](double x) { return std::isfinite(x) && std::abs(x) <= kMaxStudyMagnitude; };
  if (spec.name.empty()) Fail("name", "must not be empty");
  if (spec.csv.empty()) Fail("csv", "must name the file the rows go to");
  std::set<std::string> seen;
  if (UsesVariables(spec.kind)) {
    if (!spec.parameters.empty()) {
      Fail("parameters", fmt::format("a {} study varies design variables (\"variables\"), not model "
                                     "parameters; use a montecarlo study for those",
                                     ToString(spec.kind)));
    }
    const std::size_t max_vars = spec.kind == StudyKind::kGrid ? 3 : kNumDesignVariables;
    if (spec.variables.empty() || spec.variables.size() > max_vars) {
      Fail("variables", fmt::format("a {} study needs 1 to {} design variables, not {}",
                                    ToString(spec.kind), max_vars, spec.variables.size()));
    }
    for (std::size_t i = 0; i < spec.variables.size(); ++i) {
      const StudyVariable& v = spec.variables[i];
      const std::string at = fmt::format("variables[{}]", i);
      const auto index = FindDesignVariable(v.name);
      if (!index) {
        Fail(at + ".name",
             fmt::format("unknown design variable \"{}\" (expected one of: {})", v.name, DesignNames()));
      }
      if (!seen.insert(v.name).second) Fail(at + ".name", fmt::format("\"{}\" is listed twice", v.name));
      if (!number(v.lower) || !number(v.upper) || !(v.lower < v.upper)) {
        Fail(at, fmt::format("lower ({:g}) must be below upper ({:g}), both finite and within "
                             "+-{:g}",
                             v.lower, v.upper, kMaxStudyMagnitude));
      }
      const double lo = bounds ? bounds->lower[*index] : v.lower;
      const double hi = bounds ? bounds->upper[*index] : v.upper;
      if (v.lower < lo || v.upper > hi) {
        Fail(at, fmt::format("the range [{:g}, {:g}] {} leaves {}'s bounds [{:g}, {:g}]", v.lower,
                             v.upper, DesignTable()[*index].unit, v.name, lo, hi));
      }
      if (spec.kind == StudyKind::kGrid && (v.count < 2 || v.count > 10000)) {
        Fail(at + ".count", fmt::format("must be from 2 to 10000, not {}", v.count));
      }
    }
  } else {
    if (!spec.variables.empty()) {
      Fail("variables", "a montecarlo study draws model parameters (\"parameters\"), not a range of "
                        "design variables");
    }
    if (spec.parameters.empty()) Fail("parameters", "a montecarlo study needs at least one parameter");
    for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
      const StudyParameter& p = spec.parameters[i];
      const std::string at = fmt::format("parameters[{}]", i);
      if (!FindUncertainQuantity(p.name) && !FindDesignVariable(p.name)) {
        Fail(at + ".name", fmt::format("unknown parameter \"{}\" (expected a model quantity: {}; or a "
                                       "design variable: {})",
                                       p.name, QuantityNames(), DesignNames()));
      }
      if (!seen.insert(p.name).second) Fail(at + ".name", fmt::format("\"{}\" is listed twice", p.name));
      if (!number(p.a) || !number(p.b)) {
        Fail(at, fmt::format("its numbers must be finite and within +-{:g}", kMaxStudyMagnitude));
      }
      if (p.distribution == Distribution::kNormal && !(p.b > 0)) {
        Fail(at + ".sd", fmt::format("the standard deviation must be positive, not {:g}", p.b));
      }
      if (p.distribution == Distribution::kUniform && !(p.a < p.b)) {
        Fail(at, fmt::format("lower ({:g}) must be below upper ({:g})", p.a, p.b));
      }
    }
  }
  if (seen.count("lock_number") && seen.count("blade_inertia")) {
    Fail("parameters", "lock_number and blade_inertia both set the blade inertia: draw one of them");
  }
  // What a kind does not use stays at its default, as the session file (which leaves it out) has it.
  if (spec.kind == StudyKind::kGrid && (spec.points != 0 || spec.seed != 1)) {
    Fail(spec.points != 0 ? "points" : "seed",
         "a grid has neither a point count (its counts' product) nor a seed (it draws nothing)");
  }
  if (spec.kind != StudyKind::kMultistart && spec.max_iterations != StudySpec{}.max_iterations) {
    Fail("max_iterations", "only a multistart study runs optimizations");
  }
  if (UsesPointCount(spec.kind)) {
    const long long limit = spec.kind == StudyKind::kMultistart ? 10000 : kMaxStudyPoints;
    if (spec.points < 1 || spec.points > limit) {
      Fail("points", fmt::format("must be from 1 to {}, not {}", limit, spec.points));
    }
  } else {
    long long n = 1;
    for (const auto& v : spec.variables) n *= v.count;
    if (n > kMaxStudyPoints) {
      Fail("variables", fmt::format("the grid has {} points, more than the {} a study may have", n,
                                    kMaxStudyPoints));
    }
  }
  if (spec.kind == StudyKind::kMultistart && (spec.max_iterations < 1 || spec.max_iterations > 1000)) {
    Fail("max_iterations", fmt::format("must be from 1 to 1000, not {}", spec.max_iterations));
  }
}

long long StudyPointCount(const StudySpec& spec) {
  if (spec.kind != StudyKind::kGrid) return spec.points;
  long long n = 1;
  for (const auto& v : spec.variables) n *= v.count;
  return n;
}

std::vector<std::string> StudyInputNames(const StudySpec& spec) {
  std::vector<std::string> names;
  if (spec.kind == StudyKind::kMonteCarlo) {
    for (const auto& p : spec.parameters) names.push_back(p.name);
  } else {
    for (const auto& v : spec.variables) names.push_back(v.name);
  }
  return names;
}

StudyPlan::StudyPlan(StudySpec spec, const DesignBounds& bounds) : spec_(std::move(spec)) {
  ValidateStudy(spec_, bounds);
  size_ = StudyPointCount(spec_);
  if (spec_.kind != StudyKind::kLhs && spec_.kind != StudyKind::kMultistart) return;
  // Latin hypercube: for each variable a random permutation of the n strata (Fisher-Yates driven
  // by the counter-based generator), a uniform position within each stratum.
  const std::size_t m = spec_.variables.size();
  const auto n = static_cast<std::uint64_t>(size_);
  drawn_.assign(n * m, 0.0);
  std::vector<std::uint64_t> strata(n);
  for (std::size_t j = 0; j < m; ++j) {
    std::iota(strata.begin(), strata.end(), std::uint64_t{0});
    for (std::uint64_t i = n; i > 1; --i) {
      const std::uint64_t k = Below(i, Uniform01(spec_.seed, 2 * j, i, 0));
      std::swap(strata[i - 1], strata[k]);
    }
    const StudyVariable& v = spec_.variables[j];
    for (std::uint64_t i = 0; i < n; ++i) {
      const double u = (static_cast<double>(strata[i]) + Uniform01(spec_.seed, 2 * j + 1, i, 0)) /
                       static_cast<double>(n);
      drawn_[i * m + j] = v.lower + (v.upper - v.lower) * u;
    }
  }
}

std::vector<double> StudyPlan::Inputs(long long index) const {
  const auto i = static_cast<std::uint64_t>(index);
  std::vector<double> x;
  switch (spec_.kind) {
    case StudyKind::kGrid: {
      // Row-major: the last variable varies fastest.
      std::vector<int> k(spec_.variables.size());
      long long rest = index;
      for (std::size_t j = spec_.variables.size(); j-- > 0;) {
        k[j] = static_cast<int>(rest % spec_.variables[j].count);
        rest /= spec_.variables[j].count;
      }
      for (std::size_t j = 0; j < spec_.variables.size(); ++j) {
        const StudyVariable& v = spec_.variables[j];
        x.push_back(k[j] == v.count - 1 ? v.upper
                                        : v.lower + (v.upper - v.lower) * k[j] / (v.count - 1));
      }
      break;
    }
    case StudyKind::kLhs:
    case StudyKind::kMultistart: {
      const std::size_t m = spec_.variables.size();
      x.assign(drawn_.begin() + static_cast<std::ptrdiff_t>(i * m),
               drawn_.begin() + static_cast<std::ptrdiff_t>((i + 1) * m));
      break;
    }
    case StudyKind::kMonteCarlo: {
      for (std::size_t j = 0; j < spec_.parameters.size(); ++j) {
        const StudyParameter& p = spec_.parameters[j];
        const double u1 = Uniform01(spec_.seed, 1000 + j, i, 0);
        if (p.distribution == Distribution::kUniform) {
          x.push_back(p.a + (p.b - p.a) * u1);
        } else {  // Box-Muller
          const double u2 = Uniform01(spec_.seed, 1000 + j, i, 1);
          x.push_back(p.a + p.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2));
        }
      }
      break;
    }
  }
  return x;
}

void StudyPlan::Apply(long long index, Design& design, Aircraft& aircraft) const {
  const std::vector<double> x = Inputs(index);
  const std::vector<std::string> names = StudyInputNames(spec_);
  for (std::size_t j = 0; j < names.size(); ++j) {
    if (const auto v = FindDesignVariable(names[j])) {
      design[*v] = x[j];
    } else if (const UncertainQuantity* q = FindUncertainQuantity(names[j])) {
      q->set(aircraft, x[j]);
    }
  }
}

namespace {

// Whether a criterion is graded in ADS-33 Levels (its chart, or its own limits).
bool HasLevels(const ConstraintDefinition& d) {
  return d.chart_evaluation != nullptr || d.kind == ConstraintKind::kHeave ||
         d.kind == ConstraintKind::kCoupling;
}

void FillFromEvaluation(const Problem& problem, const Evaluation& ev, StudyRow& row) {
  row.status = std::string(ToString(ev.status));
  if (!ev.ok()) {
    row.message = ev.message;
    return;
  }
  row.evaluated = true;
  row.feasible = ev.feasible;
  row.objective = ev.goal();
  row.control_effort = ev.control_effort;
  row.violation = ev.violation;
  bool levelled = false, undetermined = false;
  for (std::size_t j = 0; j < ev.constraints.size() && j < row.g.size(); ++j) {
    const ConstraintValue& c = ev.constraints[j];
    const bool known = c.on && c.known && std::isfinite(c.value);
    row.g[j] = known ? std::optional<double>(c.value) : std::nullopt;
    row.levels[j] = known ? c.level : std::nullopt;
    // The design's Level: the worst of the optimized criteria that have Levels (check-only ones
    // are in their own columns); undetermined when one of them has none here.
    if (!c.on || c.cls == ConstraintClass::kCheckOnly || !HasLevels(problem.constraints[j])) continue;
    levelled = true;
    if (known && c.level) {
      row.level = std::max(row.level.value_or(1), *c.level);
    } else {
      undetermined = true;
    }
  }
  if (!levelled || undetermined) row.level.reset();
  if (ev.unknown_constraints > 0) row.message = UnknownConstraintsText(ev);
}

}  // namespace

StudyRow RunStudyPoint(const Problem& problem, const Design& design, const DesignBounds& bounds,
                       const OptimizerSettings& optimizer, const StudyPlan& plan,
                       long long index) {
  const auto blank = [&] {
    StudyRow r;
    r.index = index;
    r.inputs = plan.Inputs(index);
    r.g.assign(problem.constraints.size(), std::nullopt);
    r.levels.assign(problem.constraints.size(), std::nullopt);
    r.multistart = plan.spec().kind == StudyKind::kMultistart;
    return r;
  };
  StudyRow row = blank();
  try {
    Problem p = problem;
    Design d = design;
    plan.Apply(index, d, p.aircraft);
    ValidateAircraft(p.aircraft);
    ValidateDesignPhysics(d);
    if (plan.spec().kind == StudyKind::kMultistart) {
      OptimizerSettings s = optimizer;
      s.max_iterations = plan.spec().max_iterations;
      Optimizer opt(std::move(p), d, s, bounds);
      opt.Run();
      FillFromEvaluation(opt.problem(), opt.current(), row);
      row.status = std::string(ToString(opt.summary().status));
      row.iterations = opt.summary().iterations;
      row.final_design = opt.current().design;
      if (row.message.empty()) row.message = opt.summary().message;
    } else {
      FillFromEvaluation(p, Evaluate(p, d), row);
    }
  } catch (const std::exception& e) {
    row = blank();
    row.status = "invalid";
    row.message = e.what();
  }
  return row;
}

std::string FormatStudyNumber(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

namespace {

std::string CsvField(std::string_view text) {
  if (text.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(text);
  std::string s = "\"";
  for (char c : text) {
    if (c == '\n' || c == '\r') {
      s += ' ';
      continue;
    }
    if (c == '"') s += '"';
    s += c;
  }
  return s + "\"";
}

}  // namespace

std::string StudyCsvHeader(const StudySpec& spec, const Problem& problem) {
  std::vector<std::string> cols = {"index"};
  for (const std::string& n : StudyInputNames(spec)) cols.push_back(n);
  for (const char* c : {"status", "feasible", "level", "objective", "control_effort_deg2_s",
                        "violation"}) {
    cols.emplace_back(c);
  }
  for (const ConstraintDefinition& d : problem.constraints) cols.push_back(fmt::format("g:{}", d.id));
  for (const ConstraintDefinition& d : problem.constraints) cols.push_back(fmt::format("level:{}", d.id));
  if (spec.kind == StudyKind::kMultistart) {
    cols.emplace_back("iterations");
    for (const auto& v : DesignTable()) cols.push_back(fmt::format("final:{}", v.name));
  }
  cols.emplace_back("message");
  std::string line;
  for (const std::string& c : cols) {
    if (!line.empty()) line += ',';
    line += CsvField(c);
  }
  return line;
}

std::string StudyCsvLine(const StudyRow& row) {
  std::string s = std::to_string(row.index);
  auto add = [&s](const std::string& field) { s += "," + field; };
  for (double x : row.inputs) add(FormatStudyNumber(x));
  add(CsvField(row.status));
  add(row.evaluated ? (row.feasible ? "1" : "0") : "");
  add(row.level ? std::to_string(*row.level) : "");
  // A number that is not finite is not a result: left empty, as an unknown g is.
  auto number = [&row](double x) {
    return row.evaluated && std::isfinite(x) ? FormatStudyNumber(x) : std::string();
  };
  add(number(row.objective));
  add(number(row.control_effort));
  add(number(row.violation));
  for (const auto& g : row.g) add(g && std::isfinite(*g) ? FormatStudyNumber(*g) : "");
  for (const auto& l : row.levels) add(l ? std::to_string(*l) : "");
  if (row.multistart) {
    add(std::to_string(row.iterations));
    for (int i = 0; i < kNumDesignVariables; ++i) {
      add(row.final_design ? FormatStudyNumber((*row.final_design)[i]) : "");
    }
  }
  add(CsvField(row.message));
  return s;
}

std::optional<std::vector<std::string>> SplitCsvLine(std::string_view line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          fields.back() += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  if (quoted) return std::nullopt;
  return fields;
}

}  // namespace rotorhq
