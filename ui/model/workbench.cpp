#include "ui/model/workbench.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "core/optimize/optimizer.hpp"
#include "ui/render/format.hpp"

namespace rotorhq::ui {

WorkbenchDocument NewDocument() {
  return WorkbenchDocument(sessions::MakePreset(sessions::kDefaultPreset));
}

ChartMarks MarksOf(const std::vector<ProblemChart>& charts, const Evaluation& ev) {
  return {ChartPoints(charts, ev)};
}

IterationRecord RecordOf(const Evaluation& ev, int k, const OptimizerSettings& settings) {
  IterationRecord r = RecordOfEvaluation(ev, "evaluation", /*accepted=*/true, settings,
                                         "evaluated in the workbench");
  r.k = k;
  r.wall_time_s = ev.seconds;
  return r;
}

namespace {

std::string VarLabel(int var) {
  return std::string(DesignTable()[static_cast<std::size_t>(var)].name);
}

}  // namespace

Workbench::Workbench(WorkbenchDocument doc, hq::ChartSet charts, std::string path)
    : doc_(std::move(doc)),
      // Fails now, naming the chart, rather than on the worker thread.
      problem_(std::make_shared<const Problem>(
          MakeProblem(doc_.aircraft, doc_.problem, std::move(charts), "the session's charts",
                      StandardConstraints()))),
      charts_(ProblemCharts(*problem_)),
      path_(std::move(path)) {
  marks_.assign(doc_.history.size(), NoMarks());
  ApplyUiState(doc_.view);
}

WorkbenchDocument Workbench::DocumentForSave(const nlohmann::json& ui_state) const {
  WorkbenchDocument d = doc_;
  d.view = ui_state;
  return d;
}

ChartMarks Workbench::NoMarks() const {
  return {std::vector<std::optional<hq::ChartPoint>>(charts_.size())};
}

void Workbench::PushUndo(std::string what) {
  undo_.push_back({doc_.design, doc_.optimizer, doc_.problem, problem_, std::move(what)});
  if (undo_.size() > 500) undo_.erase(undo_.begin());
  redo_.clear();
  modified_ = true;
}

std::optional<std::string> Workbench::SetValue(int var, double value) {
  if (var < 0 || var >= kNumDesignVariables) return "no such design variable.";
  const auto& info = DesignTable()[static_cast<std::size_t>(var)];
  const std::size_t i = static_cast<std::size_t>(var);
  if (!std::isfinite(value)) return fmt::format("{} must be a finite number.", info.name);
  const double lo = doc_.bounds.lower[i], hi = doc_.bounds.upper[i];
  if (value < lo || value > hi) {
    return fmt::format("{} is outside the bounds of {} ({} .. {} {}).", FormatShort(value, 4),
                       info.name, FormatShort(lo, 4), FormatShort(hi, 4), info.unit);
  }
  Design d = doc_.design;
  d[var] = value;
  try {
    ValidateDesignPhysics(d);
  } catch (const std::invalid_argument& e) {
    return std::string(e.what());
  }
  if (d == doc_.design) return std::nullopt;
  PushUndo(fmt::format("{} = {}", info.name, FormatValue(value)));
  doc_.design = d;
  return std::nullopt;
}

std::optional<std::string> Workbench::Nudge(int var, int direction) {
  if (var < 0 || var >= kNumDesignVariables) return "no such design variable.";
  const std::size_t i = static_cast<std::size_t>(var);
  const auto& info = DesignTable()[i];
  const double lo = doc_.bounds.lower[i], hi = doc_.bounds.upper[i];
  const double v = doc_.design[var];
  if (direction > 0 && v >= hi) {
    return fmt::format("{} is at its upper bound {} {}.", info.name, FormatShort(hi, 4), info.unit);
  }
  if (direction < 0 && v <= lo) {
    return fmt::format("{} is at its lower bound {} {}.", info.name, FormatShort(lo, 4), info.unit);
  }
  double target = v + direction * Step(var);
  // Snap to a multiple of the step so repeated nudges give round numbers (1e-9 guards rounding).
  const double step = Step(var);
  const double snapped = std::round(target / step) * step;
  if (std::abs(snapped - target) < 1e-9 * std::max(1.0, std::abs(target))) target = snapped;
  target = std::clamp(target, lo, hi);
  return SetValue(var, target);
}

std::optional<std::string> Workbench::SetDesign(const Design& d, const std::string& what) {
  try {
    ValidateDesign(d, doc_.bounds);
    ValidateDesignPhysics(d);
  } catch (const std::invalid_argument& e) {
    return std::string(e.what());
  }
  if (d == doc_.design) return std::nullopt;
  PushUndo(what);
  doc_.design = d;
  return std::nullopt;
}

double Workbench::Step(int var) const {
  const std::size_t i = static_cast<std::size_t>(var);
  return DesignTable()[i].nudge_step * std::pow(10.0, step_exponent_[i]);
}

void Workbench::ScaleStep(int var, int direction) {
  if (var < 0 || var >= kNumDesignVariables) return;
  int& e = step_exponent_[static_cast<std::size_t>(var)];
  e = std::clamp(e + (direction > 0 ? 1 : -1), kMinStepExponent, kMaxStepExponent);
}

void Workbench::SetGradientMethod(GradientMethod m) {
  if (doc_.optimizer.roll_quickness_gradient == m && doc_.optimizer.pitch_quickness_gradient == m)
    return;
  PushUndo(fmt::format("gradient method {}", ToString(m)));
  doc_.optimizer.roll_quickness_gradient = m;
  doc_.optimizer.pitch_quickness_gradient = m;
}

void Workbench::SetAlgorithm(Algorithm a) {
  if (doc_.optimizer.algorithm == a) return;
  PushUndo(fmt::format("algorithm {}", ToString(a)));
  doc_.optimizer.algorithm = a;
}

std::optional<std::string> Workbench::SetProblemSettings(const ProblemSettings& settings,
                                                         const std::string& what) {
  std::shared_ptr<const Problem> rebuilt;
  try {
    // The same charts and constraint registry: only the settings change (the charts a problem
    // shows, charts_, stay those of its constraints).
    rebuilt = std::make_shared<const Problem>(MakeProblem(
        doc_.aircraft, settings, problem_->charts, "the session's charts", problem_->constraints));
  } catch (const std::invalid_argument& e) {
    return std::string(e.what());
  }
  PushUndo(what);
  doc_.problem = settings;
  problem_ = std::move(rebuilt);
  return std::nullopt;
}

std::optional<std::string> Workbench::SetConstraintClass(std::string_view id, ConstraintClass c) {
  const ConstraintDefinition* def = problem_->constraints.Find(id);
  if (!def) return fmt::format("the problem has no constraint '{}'.", id);
  if (ClassOf(*def, doc_.problem.constraints) == c) return std::nullopt;
  ProblemSettings next = doc_.problem;
  // Kept only where it differs from the default, as the session file keeps it.
  if (c == def->default_class)
    next.constraints.classes.erase(def->id);
  else
    next.constraints.classes[def->id] = c;
  return SetProblemSettings(next, fmt::format("{} {}", id, ToString(c)));
}

std::optional<std::string> Workbench::SetConstraintOn(std::string_view id, bool on) {
  const ConstraintDefinition* def = problem_->constraints.Find(id);
  if (!def) return fmt::format("the problem has no constraint '{}'.", id);
  if (IsOn(*def, doc_.problem.constraints) == on) return std::nullopt;
  ProblemSettings next = doc_.problem;
  if (on)
    next.constraints.off.erase(def->id);
  else
    next.constraints.off.insert(def->id);
  return SetProblemSettings(next, fmt::format("{} {}", id, on ? "on" : "off"));
}

std::optional<std::string> Workbench::SetDesignMargin(double margin) {
  if (!std::isfinite(margin) || margin < 0 || margin > kMaxDesignMargin) {
    return fmt::format("the design margin must be between 0 and {} %.",
                       FormatShort(100 * kMaxDesignMargin, 3));
  }
  if (margin == doc_.problem.constraints.design_margin) return std::nullopt;
  ProblemSettings next = doc_.problem;
  next.constraints.design_margin = margin;
  return SetProblemSettings(next,
                            fmt::format("design margin {} %", FormatShort(100 * margin, 3)));
}

std::optional<std::string> Workbench::AdoptDesignAndMargin(const Design& d, double margin,
                                                           const std::string& what) {
  try {
    ValidateDesign(d, doc_.bounds);
    ValidateDesignPhysics(d);
  } catch (const std::invalid_argument& e) {
    return std::string(e.what());
  }
  if (margin == doc_.problem.constraints.design_margin) {
    if (d == doc_.design) return std::nullopt;
    PushUndo(what);
  } else {
    if (auto err = SetDesignMargin(margin)) return err;
    undo_.back().what = what;  // one edit: the margin's entry holds the design before it too
  }
  doc_.design = d;
  return std::nullopt;
}

bool Workbench::Undo() { return Revert(undo_, redo_); }

bool Workbench::Redo() { return Revert(redo_, undo_); }

bool Workbench::Revert(std::vector<Edit>& from, std::vector<Edit>& to) {
  if (from.empty()) return false;
  to.push_back({doc_.design, doc_.optimizer, doc_.problem, problem_, from.back().what});
  doc_.design = from.back().design;
  doc_.optimizer = from.back().settings;
  doc_.problem = from.back().problem_settings;
  problem_ = from.back().problem;
  from.pop_back();
  modified_ = true;
  return true;
}

bool Workbench::RecordEvaluation(const Evaluation& ev) {
  if (!ev.ok() || !(ev.design == doc_.design)) return false;
  if (!doc_.history.empty() && doc_.history.back().design == ev.design) {
    // Already recorded (e.g. an optimizer iteration): fill in its chart points if they were
    // missing.
    if (marks_.back().empty()) marks_.back() = MarksOf(charts_, ev);
    return false;
  }
  int k = 0;
  for (const auto& r : doc_.history)
    if (r.kind == "iteration") k = r.k;
  doc_.history.push_back(RecordOf(ev, k, doc_.optimizer));
  marks_.push_back(MarksOf(charts_, ev));
  // Evaluation records are derived data (the edit that caused them already marked the document
  // modified), so recording one alone does not ask for a save.
  return true;
}

void Workbench::AppendRecord(IterationRecord record, const Evaluation* ev) {
  doc_.history.push_back(std::move(record));
  marks_.push_back(ev ? MarksOf(charts_, *ev) : NoMarks());
  modified_ = true;
}

std::optional<std::string> Workbench::RestoreHistory(int index) {
  if (index < 0 || index >= static_cast<int>(doc_.history.size())) return "no such history entry.";
  const IterationRecord& r = doc_.history[static_cast<std::size_t>(index)];
  return SetDesign(r.design,
                   fmt::format("restore history entry {} ({} k={})", index + 1, r.kind, r.k));
}

nlohmann::json Workbench::UiState(nlohmann::json view, bool with_trail) const {
  if (!view.is_object()) view = nlohmann::json::object();
  view["format"] = "rotorhq-workbench-ui";
  view["version"] = 1;
  nlohmann::json steps = nlohmann::json::object();
  for (int i = 0; i < kNumDesignVariables; ++i) {
    if (step_exponent_[static_cast<std::size_t>(i)] != 0)
      steps[VarLabel(i)] = step_exponent_[static_cast<std::size_t>(i)];
  }
  view["step_exponents"] = steps;
  if (!with_trail) return view;
  nlohmann::json trail = nlohmann::json::array();
  for (const ChartMarks& m : marks_) {
    nlohmann::json entry = nlohmann::json::array();
    for (const auto& p : m.points)
      entry.push_back(p ? nlohmann::json::array({p->x, p->y}) : nlohmann::json());
    trail.push_back(entry);
  }
  view["trail_si"] = trail;
  return view;
}

void Workbench::ApplyUiState(const nlohmann::json& ui) {
  // The ui state is advisory: anything missing or malformed falls back to the defaults.
  if (!ui.is_object()) return;
  if (auto it = ui.find("step_exponents"); it != ui.end() && it->is_object()) {
    for (auto& [name, value] : it->items()) {
      const auto var = FindDesignVariable(name);
      if (var && value.is_number_integer()) {
        step_exponent_[static_cast<std::size_t>(*var)] =
            std::clamp(value.get<int>(), kMinStepExponent, kMaxStepExponent);
      }
    }
  }
  // The trail of the saved history; records recovered from the journal after it have none yet.
  if (auto it = ui.find("trail_si");
      it != ui.end() && it->is_array() && it->size() <= doc_.history.size()) {
    for (std::size_t k = 0; k < it->size(); ++k) {
      const auto& entry = (*it)[k];
      if (!entry.is_array() || entry.size() != charts_.size()) continue;
      for (std::size_t c = 0; c < charts_.size(); ++c) {
        const auto& p = entry[c];
        if (p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number()) {
          marks_[k].points[c] = hq::ChartPoint{p[0].get<double>(), p[1].get<double>()};
        }
      }
    }
  }
}

void Workbench::SetStudy(sessions::SessionStudy study) {
  for (auto& s : doc_.studies) {
    if (s.spec.name == study.spec.name) {
      s = std::move(study);
      modified_ = true;
      return;
    }
  }
  doc_.studies.push_back(std::move(study));
  modified_ = true;
}

}  // namespace rotorhq::ui
