// The study view (T): the session's studies read from their CSVs, shown as design-space maps or
// Monte Carlo histograms; r runs or resumes the shown study on the study worker's thread.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "ui/app/controller.hpp"
#include "ui/app/controller_support.hpp"
#include "sessions/study_file.hpp"

namespace rotorhq::ui {

using namespace controller_support;

void Controller::ToggleStudyView() {
  view_.study = !view_.study;
  if (!view_.study) return;
  const int n = static_cast<int>(wb_->studies().size());
  view_.study_index = n ? std::clamp(view_.study_index, 0, n - 1) : 0;
  ReloadStudyTable();
}

void Controller::ReloadStudyTable() {
  study_loaded_at_ = Now();
  const auto& studies = wb_->studies();
  if (studies.empty()) {
    study_table_ = StudyTable{};
    return;
  }
  const auto& st = studies[static_cast<std::size_t>(view_.study_index)];
  study_table_ = LoadStudyTable(StudyCsvPath(st, wb_->path()), &st.spec);
  const int nc = static_cast<int>(study_table_.constraints.size());
  if (view_.study_constraint >= nc) view_.study_constraint = nc ? 0 : -1;
}

void Controller::HandleStudyKey(const Key& key) {
  if (!view_.study) {
    ToggleStudyView();
    return;
  }
  using C = Key::Code;
  const int n = static_cast<int>(wb_->studies().size());
  if (key.code == C::kEscape || key.Is(U'T') || key.Is(U'q')) {
    view_.study = false;
    return;
  }
  if (key.code == C::kTab || key.code == C::kRight || key.code == C::kBackTab ||
      key.code == C::kLeft) {
    if (n == 0) return;
    const int d = key.code == C::kTab || key.code == C::kRight ? 1 : n - 1;
    view_.study_index = (view_.study_index + d) % n;
    ReloadStudyTable();
    return;
  }
  if (key.Is(U'c') || key.Is(U'C')) {
    // -1 (the objective), then each constraint of the CSV.
    const int nc = static_cast<int>(study_table_.constraints.size());
    const int d = key.Is(U'c') ? 1 : nc;
    view_.study_constraint = (view_.study_constraint + 1 + d) % (nc + 1) - 1;
    return;
  }
  if (key.Is(U'r')) {
    RunStudy();
    return;
  }
  if (key.Is(U'x')) {
    if (study_worker_->running()) {
      study_worker_->Stop();
      Info("stopping the study after the points in progress (r resumes it)");
    }
    return;
  }
  // Saving, the message log and the help work from the view too (it stays open).
  if (key.Is(U's') || key.Is(U'S') || key.Is(U'l') || key.Is(U'?')) {
    view_.study = false;
    HandleKey(key);
    view_.study = true;
  }
}

void Controller::RunStudy() {
  if (read_only_) {
    Error("this session is open read-only: a study's summary could not be saved in it");
    return;
  }
  if (wb_->path().empty()) {
    Error("save the session first (s or S): a study's rows go to a CSV beside the session file");
    return;
  }
  if (study_worker_->running()) {
    Warn("a study is running; x stops it");
    return;
  }
  sessions::SessionStudy study;
  if (wb_->studies().empty()) {
    // A map of the selected variable and the next one over their bounds.
    const int a = view_.selected, b = (view_.selected + 1) % kNumDesignVariables;
    const DesignBounds& bounds = wb_->document().bounds;
    StudySpec& spec = study.spec;
    spec.kind = StudyKind::kGrid;
    for (int v : {a, b}) {
      const auto k = static_cast<std::size_t>(v);
      spec.variables.push_back(
          {std::string(DesignTable()[k].name), bounds.lower[k], bounds.upper[k], 12});
    }
    spec.name = fmt::format("map {} x {}", spec.variables[0].name, spec.variables[1].name);
    spec.csv = std::filesystem::path(wb_->path()).stem().string() + ".map-" +
               spec.variables[0].name + "-" + spec.variables[1].name + ".csv";
  } else {
    study = wb_->studies()[static_cast<std::size_t>(view_.study_index)];
  }
  // The rows depend on the session as it is on screen (the design, perhaps not saved yet).
  const std::string basis = sessions::StudyBasis(wb_->document(), study.spec, wb_->path());
  if (auto err = study_worker_->Start(study, StudyCsvPath(study, wb_->path()), wb_->problem(),
                                      wb_->design(), wb_->document().bounds, wb_->settings(), basis,
                                      tag_)) {
    Error(fmt::format("study \"{}\" not started: {}", study.spec.name, *err));
    return;
  }
  if (wb_->studies().empty()) {
    wb_->SetStudy(study);  // the new map, once it runs
    view_.study_index = 0;
  }
  Info(fmt::format("study \"{}\" running on every core (x stops it; the rows go to {})",
                   study.spec.name, study.spec.csv));
  ReloadStudyTable();
}

bool Controller::TakeStudy() {
  bool changed = false;
  if (study_worker_->running() && view_.study && Now() - study_loaded_at_ > 1.0) {
    ReloadStudyTable();  // the map fills in as the points arrive
    changed = true;
  }
  auto f = study_worker_->TakeFinished();
  if (!f) return changed;
  if (f->tag != tag_) return true;  // a document that has been closed: its CSV keeps the rows
  wb_->SetStudy(f->study);
  const std::string what = fmt::format("study \"{}\": {} points computed in {:.0f} s", f->study.spec.name,
                                       f->computed, f->seconds);
  if (!f->error.empty()) {
    Error(fmt::format("{}; stopped: {}", what, f->error));
  } else if (!f->complete) {
    Info(fmt::format("{}; stopped before its end (r resumes it)", what));
  } else {
    Info(fmt::format("{}; summary in the session (s saves it)", what));
  }
  if (view_.study) ReloadStudyTable();
  return true;
}

StudyView Controller::StudyPanel() const {
  StudyView v;
  const auto& studies = wb_->studies();
  if (studies.empty()) {
    v.visible = true;
    v.title = "Studies";
    v.empty_note =
        "This session has no study. r maps the selected design variable and the next one (12 x 12 "
        "points over their bounds); rotorhq study --session FILE describes others (README "
        "\"Trade studies\").";
  } else {
    const int i = std::clamp(view_.study_index, 0, static_cast<int>(studies.size()) - 1);
    v = MakeStudyView(study_table_, studies[static_cast<std::size_t>(i)], i,
                      static_cast<int>(studies.size()), view_.study_constraint, wb_->design());
  }
  if (study_worker_->running()) {
    const StudyWorker::Progress p = study_worker_->progress();
    v.progress = fmt::format("running \"{}\": {}/{} points, {:.0f} s (x stops)", p.name, p.done,
                             p.total, p.seconds);
  }
  return v;
}

}  // namespace rotorhq::ui
