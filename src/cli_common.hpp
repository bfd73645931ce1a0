#pragma once
/// \file
/// Shared pieces of the command-line front end: the command registry and the error convention.
/// Every user or file error reaches the user as one sentence on stderr and exit code 2.

#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>

#include "core/optimize/settings.hpp"

namespace rotorhq::cli {

/// The action of the sub-command the user chose; set by that sub-command's parse callback and run
/// after parsing, so that its exceptions are reported by main's single error boundary.
using Runner = std::function<int()>;

/// A bad argument or a bad input file: reported as one sentence, exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A numerical failure the user can act on (trim not converged, ...): one sentence, exit code 3.
struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

constexpr int kExitOk = 0;
constexpr int kExitUsage = 2;
/// A numerical failure the user can act on (trim not converged, integrator failure): reported,
/// exit 3.
constexpr int kExitNumerical = 3;

// Registration functions, one per command family (each in its own .cpp).
void RegisterModelCommands(CLI::App& app, Runner& selected);     // trim, linearize, modes, simulate
void RegisterAnalyzeCommand(CLI::App& app, Runner& selected);    // analyze freqresp|bandwidth|...
void RegisterEvalCommand(CLI::App& app, Runner& selected);       // eval
void RegisterGradientCommand(CLI::App& app, Runner& selected);   // gradient
void RegisterOptimizeCommand(CLI::App& app, Runner& selected);   // optimize
void RegisterTuiCommand(CLI::App& app, Runner& selected);        // tui [FILE]: the workbench
void RegisterReproduceCommand(CLI::App& app, Runner& selected);  // reproduce table1|fig2|...|all
void RegisterSessionCommands(CLI::App& app, Runner& selected);   // session new|show|validate|...
void RegisterStudyCommand(CLI::App& app, Runner& selected);      // study: grid, lhs, montecarlo, ...
void RegisterReportCommand(CLI::App& app, Runner& selected);     // report: the HTML design review

/// The --gradients / --method and --fit-weighting values, or a UsageError naming the choices
/// (gradient_command.cpp).
GradientMethod ParseMethodOrThrow(const std::string& text);
FitWeighting ParseFitWeightingOrThrow(const std::string& text);

/// The workbench on `session_path` with every service, the HTML report (H) included
/// (report_command.cpp).
int RunFullWorkbench(const std::string& session_path);

/// What `rotorhq` does without a command: the default case's trim, modes and a roll-step summary.
int RunDefaultSummary();

}  // namespace rotorhq::cli
