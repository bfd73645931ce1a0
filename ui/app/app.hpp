#pragma once
/// \file
/// The workbench's main loop: terminal, worker thread, controller. The UI thread only handles keys,
/// collects results and draws; it waits in poll() on the keyboard, a wake-up pipe the worker and
/// the optimizer write to, and the capture pipe of stdout/stderr, so a finished evaluation is on
/// the screen within one frame.

#include <memory>
#include <string>

#include "ui/app/controller.hpp"
#include "ui/app/margin_search_driver.hpp"
#include "ui/app/optimizer_driver.hpp"
#include "ui/app/response_overlay.hpp"
#include "ui/app/session_store.hpp"

namespace rotorhq::ui {

/// What the workbench runs with. Null members get the defaults: the optimizer placeholder, the
/// rotorhq session files with their journal, the overlay of the chosen low-order model, core's
/// design-margin search.
struct WorkbenchServices {
  std::unique_ptr<OptimizerDriver> optimizer;
  std::unique_ptr<MarginSearchDriver> margin_search;
  std::unique_ptr<SessionStore> store;
  std::shared_ptr<const ResponseOverlay> overlay;
  /// The HTML report of H (src sets it; null: H says it is not available).
  ReportWriter report = nullptr;
};

/// Opens the workbench on `session_path` (loaded when the file exists, created on the first save
/// otherwise; "" starts an unsaved session on the built-in case). Returns the process exit code.
/// Throws std::invalid_argument (one sentence) when the file cannot be read, before the screen is
/// taken.
int RunWorkbench(const std::string& session_path, WorkbenchServices services);

/// The same with the default services: what `rotorhq tui [FILE]` and `rotorhq` on a terminal call.
int RunWorkbench(const std::string& session_path);

}  // namespace rotorhq::ui
