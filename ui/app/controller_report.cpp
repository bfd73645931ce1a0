// The HTML report (H): its file-name prompt, and the report written on a thread of its own (an
// evaluation and the chart trail take a second or two) while the workbench stays responsive.
#include <fmt/format.h>

#include <filesystem>

#include "ui/app/controller.hpp"

namespace rotorhq::ui {

std::string ReportPathFor(const std::string& session_path) {
  if (session_path.empty()) return "rotorhq-report.html";
  std::filesystem::path p(session_path);
  p.replace_extension(".html");
  return p.string();
}

void Controller::AskReport() {
  if (!services_.report) {
    Warn("the HTML report is not available in this workbench (rotorhq report --session FILE).");
    return;
  }
  if (report_.valid()) {
    Warn(fmt::format("a report is being written to '{}'; wait for it.", report_path_));
    return;
  }
  prompt_ = Prompt{PromptKind::kReport, 0, ReportPathFor(wb_->path()), "", ""};
}

void Controller::StartReport(const std::string& out) {
  // The session as it is now (unsaved edits and history included; the chart points of its
  // history in the view, so that they are not computed again), copied for the thread.
  sessions::Session session = wb_->document();
  session.view = wb_->UiState(ViewJson());
  report_path_ = out;
  report_since_ = Now();
  report_ = std::async(std::launch::async,
                       [writer = services_.report, session = std::move(session), charts = charts_,
                        path = wb_->path(), out, unsaved = wb_->modified()] {
                         writer(session, charts, path, out, unsaved);
                       });
  Info(fmt::format("writing the HTML report {}to '{}'...",
                   view_.history_cursor ? "of the current design (not the entry shown) " : "",
                   out));
}

bool Controller::TakeReport() {
  if (!report_.valid() || report_.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
    return false;
  try {
    report_.get();
    Info(fmt::format("wrote the HTML report to '{}' ({:.1f} s): open it in a browser.",
                     report_path_, Now() - report_since_));
  } catch (const std::exception& e) {
    Error(fmt::format("no report written: {}", e.what()));
  }
  return true;
}

}  // namespace rotorhq::ui
