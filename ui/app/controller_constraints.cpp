// The controller's constraint keys: the selected constraint row (J K), its class (c C) and
// whether it is on (e), and the design margin prompt (M). Each edit is the workbench's (undoable);
// the problem is rebuilt there and Poll evaluates the design for it.
#include <fmt/format.h>

#include "ui/app/controller.hpp"
#include "ui/app/controller_support.hpp"
#include "ui/render/format.hpp"

namespace rotorhq::ui {

using namespace controller_support;

const ConstraintDefinition* Controller::SelectedConstraint() const {
  const ConstraintRegistry& reg = wb_->problem()->constraints;
  if (reg.empty()) return nullptr;
  const int n = static_cast<int>(reg.size());
  return &reg[static_cast<std::size_t>(std::clamp(view_.selected_constraint, 0, n - 1))];
}

std::string Controller::DescribeConstraint() const {
  const ConstraintDefinition* def = SelectedConstraint();
  if (!def) return "the problem has no constraints";
  const ConstraintSettings& cs = wb_->problem()->settings.constraints;
  std::string text = fmt::format("{}: {}", def->id,
                                 IsOn(*def, cs) ? ToString(ClassOf(*def, cs)) : "switched off");
  const Snapshot snap = MakeSnapshot({}, 0);
  for (const ConstraintRow& r : snap.constraints) {
    if (r.name == def->id && !r.margins.empty() && !snap.status.out_of_date) {
      text += ", " + r.margins;
      break;
    }
  }
  return text;
}

void Controller::SelectConstraint(int direction) {
  const int n = static_cast<int>(wb_->problem()->constraints.size());
  if (n == 0) return;
  view_.selected_constraint = ((view_.selected_constraint + direction) % n + n) % n;
  // The first page keeps the selected row in view (constraints_panel.cpp), whatever its g.
  view_.constraint_page = 0;
  view_.compact_side = CompactSide::kConstraints;
  Info(fmt::format("{}  (c C class, e on/off)", DescribeConstraint()));
}

void Controller::CycleConstraintClass(int direction) {
  if (!EditAllowed()) return;
  const ConstraintDefinition* def = SelectedConstraint();
  if (!def) return;
  const ConstraintSettings& cs = wb_->problem()->settings.constraints;
  constexpr int kClasses = static_cast<int>(std::size(kConstraintClasses));
  int at = 0;
  while (at < kClasses && kConstraintClasses[at] != ClassOf(*def, cs)) ++at;
  const ConstraintClass next = kConstraintClasses[((at + direction) % kClasses + kClasses) % kClasses];
  const std::string id = def->id;  // the edit rebuilds the problem (and its registry)
  if (auto err = wb_->SetConstraintClass(id, next)) {
    Error(*err);
    return;
  }
  LeaveHistory();
  const bool on = IsOn(*SelectedConstraint(), wb_->problem()->settings.constraints);
  Info(fmt::format("{}: {}{}; u undoes", id, ToString(next),
                   on ? "" : " (switched off: e switches it on)"));
}

void Controller::ToggleConstraint() {
  if (!EditAllowed()) return;
  const ConstraintDefinition* def = SelectedConstraint();
  if (!def) return;
  const bool on = !IsOn(*def, wb_->problem()->settings.constraints);
  const std::string id = def->id;
  if (auto err = wb_->SetConstraintOn(id, on)) {
    Error(*err);
    return;
  }
  LeaveHistory();
  Info(on ? fmt::format("{} switched on; u undoes", id)
          : fmt::format("{} switched off: not evaluated, not optimized; u undoes", id));
}

std::optional<std::string> Controller::SubmitMargin(const std::string& text) {
  const ParsedNumber parsed = ParseNumber(text);
  if (!parsed.value) return parsed.error;
  const double percent = *parsed.value;
  if (percent < 0 || percent > 100 * kMaxDesignMargin) {
    return fmt::format("the design margin must be between 0 and {} % (of the Level 1-2 width).",
                       FormatShort(100 * kMaxDesignMargin, 3));
  }
  if (auto err = wb_->SetDesignMargin(percent / 100)) return err;
  LeaveHistory();
  Info(percent == 0 ? std::string("design margin 0: the real Level 1 boundaries; u undoes")
                    : fmt::format("design margin {} %: every Level 1 boundary moved in by {} % of "
                                  "the Level 1-2 width, stability margins ×{}; u undoes",
                                  FormatShort(percent, 3), FormatShort(percent, 3),
                                  FormatShort(1 + percent / 100, 3)));
  return std::nullopt;
}

}  // namespace rotorhq::ui
