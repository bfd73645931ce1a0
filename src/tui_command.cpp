// rotorhq tui [FILE] | tui --session FILE: the terminal workbench (ui/app/app.hpp).
#include <memory>
#include <string>

#include "src/cli_common.hpp"

namespace rotorhq::cli {

void RegisterTuiCommand(CLI::App& app, Runner& selected) {
  auto file = std::make_shared<std::string>();
  auto session = std::make_shared<std::string>();
  auto* tui = app.add_subcommand("tui",
                                 "Open the interactive workbench on a session file (created on the "
                                 "first save) or a new session");
  tui->add_option("FILE", *file, "Session file to open or create");
  tui->add_option("--session", *session, "the same as FILE (the option every command takes)");
  tui->callback([&selected, file, session] {
    if (!file->empty() && !session->empty() && *file != *session) {
      throw CLI::ValidationError("--session",
                                 "give the session file once, as FILE or as --session");
    }
    selected = [file, session] { return RunFullWorkbench(file->empty() ? *session : *file); };
  });
}

}  // namespace rotorhq::cli
