#include "src/problem_options.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <utility>

#include "core/model/units.hpp"
#include "sessions/spec_file.hpp"

namespace rotorhq::cli {

void AddProblemOptions(CLI::App* cmd, ProblemOptions& o) {
  cmd->add_option("--spec", o.spec_file,
                  "ADS-33 spec file whose charts add to or replace the built-in ones");
  cmd->add_option("--roll-amplitude", o.roll_amplitude_deg,
                  "roll manoeuvre: commanded roll attitude, deg (default 20)");
  cmd->add_option("--pitch-amplitude", o.pitch_amplitude_deg,
                  "pitch manoeuvre: commanded pitch attitude, deg (default 10)");
  cmd->add_option("--rotor-margin", o.rotor_margin_per_s,
                  "rotor modes must have Re(lambda) <= -margin, 1/s (default 0.05)");
  cmd->add_option("--constrain", o.constrain,
                  "make a criterion a hard constraint, e.g. \"yaw bandwidth\" (repeatable)");
  cmd->add_option("--soft", o.soft,
                  "make a constraint soft: met once the hard ones are, if it can be (repeatable)");
  cmd->add_option("--objective", o.objective,
                  "minimize a constraint's g with the control effort (repeatable)");
  cmd->add_option("--check-only", o.check_only,
                  "only check a constraint: shown, not optimized (repeatable)");
  cmd->add_option("--off", o.off, "switch a constraint off: not evaluated (repeatable)");
  cmd->add_option("--margin", o.design_margin_percent,
                  "design margin, % of the Level 1-2 width (0-50; eigenvalue constraints: the "
                  "required stability margin times 1 + margin; default 0)");
  cmd->add_option("--objective-weight", o.objective_weight,
                  "weight of the objective-class constraints' g against the control effort, "
                  "deg^2 s per unit of g (default 10)");
}

namespace {

// Throws unless `id` (given to `option`) is a constraint.
void CheckConstraintId(const std::string& id, std::string_view option) {
  const auto& known = StandardConstraintNames();
  if (std::find(known.begin(), known.end(), id) != known.end()) return;
  std::string list;
  for (std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
  throw std::invalid_argument(
      fmt::format("{}: \"{}\" is not a constraint (the constraints are: {}).", option, id, list));
}

// Throws when an id is given to two of the class options (--constrain, --soft, --objective,
// --check-only, --off): which one would win is not the user's to guess.
void CheckNoConflicts(const ProblemOptions& o) {
  std::map<std::string, std::string_view> given;
  for (const auto& [ids, option] :
       std::initializer_list<std::pair<const std::vector<std::string>*, std::string_view>>{
           {&o.constrain, "--constrain"},
           {&o.soft, "--soft"},
           {&o.objective, "--objective"},
           {&o.check_only, "--check-only"},
           {&o.off, "--off"}}) {
    for (const std::string& id : *ids) {
      const auto [it, inserted] = given.emplace(id, option);
      if (!inserted && it->second != option) {
        throw std::invalid_argument(
            fmt::format("\"{}\" is given to both {} and {}: give each constraint one class.", id,
                        it->second, option));
      }
    }
  }
}

// Sets the class of each id of `ids` (the option `option`), which must be a constraint.
void SetClasses(const std::vector<std::string>& ids, ConstraintClass c, std::string_view option,
                ConstraintSettings& settings) {
  for (const std::string& id : ids) {
    CheckConstraintId(id, option);
    settings.classes[id] = c;
  }
}

}  // namespace

Problem MakeProblem(const Case& c, const ProblemOptions& o, ConstraintSet set) {
  ProblemSettings settings = c.session.problem;
  // The built-in spec with the session's custom spec file merged over it, then --spec's.
  hq::ChartSet charts = c.charts;
  std::string spec_name =
      c.session.spec_file ? "the session's charts" : "the built-in specification";
  if (!o.spec_file.empty()) {
    charts.Merge(sessions::LoadSpecFile(o.spec_file));
    spec_name += " merged with '" + o.spec_file + "'";
  }
  if (o.roll_amplitude_deg)
    settings.maneuvers.roll_amplitude_rad = *o.roll_amplitude_deg * kDegToRad;
  if (o.pitch_amplitude_deg)
    settings.maneuvers.pitch_amplitude_rad = *o.pitch_amplitude_deg * kDegToRad;
  if (o.rotor_margin_per_s)
    settings.constraints.rotor_stability_margin_per_s = *o.rotor_margin_per_s;
  CheckNoConflicts(o);
  SetClasses(o.constrain, ConstraintClass::kHard, "--constrain", settings.constraints);
  SetClasses(o.soft, ConstraintClass::kSoft, "--soft", settings.constraints);
  SetClasses(o.objective, ConstraintClass::kObjective, "--objective", settings.constraints);
  SetClasses(o.check_only, ConstraintClass::kCheckOnly, "--check-only", settings.constraints);
  for (const std::string& id : o.off) {
    CheckConstraintId(id, "--off");
    settings.constraints.off.insert(id);
  }
  if (o.design_margin_percent) {
    const double m = *o.design_margin_percent;
    if (!(m >= 0.0 && m <= 100 * kMaxDesignMargin)) {
      throw std::invalid_argument(fmt::format(
          "--margin: {:g} is not a design margin within 0..{:g} %.", m, 100 * kMaxDesignMargin));
    }
    settings.constraints.design_margin = m / 100.0;
  }
  if (o.objective_weight) settings.constraints.objective_weight = *o.objective_weight;
  if (set == ConstraintSet::kPaper) {
    // The paper's problem: its constraints, all hard and on, whatever the session says of the
    // others.
    settings.constraints.classes.clear();
    settings.constraints.off.clear();
    return rotorhq::MakeProblem(c.aircraft(), settings, std::move(charts), spec_name,
                                DefaultConstraints());
  }
  return rotorhq::MakeProblem(c.aircraft(), settings, std::move(charts), spec_name,
                              StandardConstraints());
}

}  // namespace rotorhq::cli
