// rotorhq: interactive terminal workbench for rotorcraft handling-qualities design optimization.
// main() only wires the sub-commands together and owns the one error boundary of the program.

#include <fmt/core.h>
#include <unistd.h>

#include <cstdio>
#include <exception>
#include <string>

#include "src/cli_common.hpp"

int main(int argc, char** argv) {
  using namespace rotorhq::cli;
  CLI::App app{
      "rotorhq - rotorcraft handling-qualities design workbench (ADS-33 moderate-amplitude "
      "constraints, Sahasrabudhe & Celi 1997)"};
  app.set_version_flag("--version", std::string("rotorhq ") + ROTORHQ_VERSION);
  app.require_subcommand(0, 1);
  app.fallthrough(false);

  Runner selected;
  RegisterModelCommands(app, selected);
  RegisterEvalCommand(app, selected);
  RegisterGradientCommand(app, selected);
  RegisterOptimizeCommand(app, selected);
  RegisterReproduceCommand(app, selected);
  RegisterAnalyzeCommand(app, selected);
  RegisterTuiCommand(app, selected);
  RegisterSessionCommands(app, selected);
  RegisterStudyCommand(app, selected);
  RegisterReportCommand(app, selected);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string msg = e.what();
    if (!msg.empty() && msg.back() != '.') msg += '.';
    fmt::print(stderr, "rotorhq: {} Run 'rotorhq --help' for usage.\n", msg);
    return kExitUsage;
  }

  // Without a command: the workbench on a terminal, the text summary otherwise (pipes, scripts).
  if (!selected) {
    selected = [] {
      if (isatty(STDIN_FILENO) && isatty(STDOUT_FILENO)) return RunFullWorkbench("");
      return RunDefaultSummary();
    };
  }
  try {
    return selected();
  } catch (const UsageError& e) {
    fmt::print(stderr, "rotorhq: {}\n", e.what());
    return kExitUsage;
  } catch (const NumericalError& e) {
    fmt::print(stderr, "rotorhq: {}\n", e.what());
    return kExitNumerical;
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "rotorhq: {}\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    fmt::print(stderr, "rotorhq: internal error: {}\n", e.what());
    return 70;
  }
}
