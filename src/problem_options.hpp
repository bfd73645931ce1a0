#pragma once
/// \file
/// Command-line options shared by the commands that evaluate the design problem (eval, gradient,
/// optimize, reproduce): a user spec file and the problem settings that are most often changed.

#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/design/problem.hpp"
#include "src/case.hpp"

namespace rotorhq::cli {

struct ProblemOptions {
  std::string spec_file;  ///< adds or replaces charts of the built-in ADS-33 specification
  std::optional<double> roll_amplitude_deg;
  std::optional<double> pitch_amplitude_deg;
  std::optional<double> rotor_margin_per_s;
  std::vector<std::string> constrain;           ///< criteria made hard constraints (--constrain)
  std::vector<std::string> soft;                ///< soft constraints (--soft)
  std::vector<std::string> objective;           ///< objective-class constraints (--objective)
  std::vector<std::string> check_only;          ///< constraints only checked (--check-only)
  std::vector<std::string> off;                 ///< constraints switched off (--off)
  std::optional<double> design_margin_percent;  ///< --margin, % of the Level 1-2 width
  std::optional<double> objective_weight;       ///< --objective-weight, deg^2 s per unit of g
};

/// Adds --spec, --roll-amplitude, --pitch-amplitude, --rotor-margin, the class options
/// (--constrain, --soft, --objective, --check-only, --off), --margin and --objective-weight to
/// `cmd`.
void AddProblemOptions(CLI::App* cmd, ProblemOptions& options);

/// Which constraints a command's problem has.
enum class ConstraintSet {
  kStandard,  ///< StandardConstraints(): the paper's and the criteria beyond it (the default)
  kPaper,     ///< DefaultConstraints(), all hard: the paper's problem (the reproductions)
};

/// The problem of `c` with the options applied (validated; throws std::invalid_argument / FileError
/// with one sentence).
Problem MakeProblem(const Case& c, const ProblemOptions& options,
                    ConstraintSet set = ConstraintSet::kStandard);

}  // namespace rotorhq::cli
