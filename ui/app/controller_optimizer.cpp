// The controller's optimizer commands (n r x), the optimizer's events taken into the document,
// and the optimizer panel.
#include <fmt/format.h>

#include "sessions/session.hpp"
#include "ui/app/controller.hpp"
#include "ui/app/controller_support.hpp"

namespace rotorhq::ui {

using namespace controller_support;

bool Controller::TakeOptimizerEvents() {
  bool changed = false;
  OptimizerDriver& opt = *services_.optimizer;
  for (OptimizerEvent& e : opt.TakeEvents()) {
    changed = true;
    switch (e.kind) {
      case OptimizerEvent::Kind::kIteration: {
        // Only a run this document prepared adds to it (never one of a document since closed).
        if (!in_run_) break;
        const int k = e.record.k;
        const bool accepted = e.record.accepted;
        const Design d = e.record.design;
        wb_->AppendRecord(e.record, e.evaluation.get());
        if (e.evaluation) {
          // The optimizer evaluated this design already; the overlay is a cheap linear simulation.
          EvaluationResult r;
          r.design = d;
          r.problem = optimizer_problem_;
          r.evaluation = e.evaluation;
          r.tag = tag_;
          ComputeOverlay(r);
          Remember(std::move(r));
        }
        if (accepted) {
          if (auto err = wb_->SetDesign(d, fmt::format("optimizer iteration {}", k))) Error(*err);
          optimizer_design_ = d;
          optimizer_status_ = fmt::format("iteration {} accepted", k);
        } else {
          optimizer_status_ = fmt::format("candidate of iteration {} rejected", k);
        }
        if (!e.record.note.empty()) optimizer_status_ += fmt::format(": {}", e.record.note);
        busy_since_ = Now();  // the next iteration starts now
        break;
      }
      case OptimizerEvent::Kind::kStateChanged:
        if (!e.message.empty()) optimizer_status_ = e.message;
        if (HasEnded(e.state) && in_run_) {
          in_run_ = false;
          int last_k = run_start_k_;
          for (const auto& rec : wb_->history())
            if (rec.kind == "iteration" && rec.accepted) last_k = std::max(last_k, rec.k);
          const int made = last_k - run_start_k_;
          std::string why = e.message.empty() ? std::string(ToString(e.state)) : e.message;
          std::string text = fmt::format("optimizer {} after {} iteration{} of this run: {}",
                                         ToString(e.state), made, made == 1 ? "" : "s", why);
          if (made == 0 && e.state != OptimizerState::kStopped) {
            text +=
                "; it made no progress from the design on screen (change the design or the "
                "settings, a / g, to go on)";
          }
          if (e.state == OptimizerState::kFailed)
            Warn(text);
          else
            Info(text);
        }
        break;
      case OptimizerEvent::Kind::kMessage:
        if (!e.message.empty()) optimizer_status_ = e.message;
        break;
    }
  }
  const bool busy = IsBusy(opt.state());
  if (busy && !optimizer_was_busy_) busy_since_ = Now();
  optimizer_was_busy_ = busy;
  return changed;
}

void Controller::PrepareOptimizer(const std::string& why) {
  LeaveHistory();
  OptimizerDriver& opt = *services_.optimizer;
  opt.Prepare(wb_->problem(), wb_->design(), wb_->document().bounds, wb_->settings(),
              wb_->history());
  optimizer_design_ = wb_->design();
  optimizer_problem_ = wb_->problem();
  optimizer_settings_ =
      sessions::StateToJson({wb_->design(), wb_->settings(), {}, {}})["optimizer"].dump();
  run_start_k_ = CountsSoFar(wb_->history()).k;
  in_run_ = true;
  if (!why.empty()) Info(why);
}

void Controller::OptimizerCommand(char32_t key) {
  if (MarginSearchRunning()) {
    // Its optimizations are the optimizer's work now: x stops the search, n and r wait for it.
    if (key == U'x') {
      services_.margin_search->Cancel();
      Info("design-margin search: stopping after the optimizer iteration in progress");
    } else {
      Warn("the design-margin search is running: x stops it (n and r wait until it ends).");
    }
    return;
  }
  OptimizerDriver& opt = *services_.optimizer;
  if (!opt.available()) {
    Warn(fmt::format("optimizer not available yet: {}", opt.unavailable_reason()));
    return;
  }
  TakeOptimizerEvents();
  const OptimizerState s = opt.state();
  const bool busy = IsBusy(s);
  if (key == U'x') {
    if (!opt.prepared() || HasEnded(s)) {
      Info(HasEnded(s) ? fmt::format("the optimizer has already {}", ToString(s))
                       : std::string("the optimizer is not running"));
      return;
    }
    opt.Stop();
    Info("optimizer: stopped (the accepted iterations stay; n or r starts a new run)");
    return;
  }
  if (busy) {
    if (key == U'r') {
      opt.Pause();
      Info("optimizer: pausing after this iteration");
    } else {
      Info("the optimizer is already computing an iteration");
    }
    return;
  }
  // Where does the next iteration start? From the design on screen, always: a new run when there
  // is none, when the last one ended, or when the design or the settings changed while paused.
  std::string why;
  if (!opt.prepared()) {
    why = "";
  } else if (HasEnded(s)) {
    why = fmt::format("in a new run from the design on screen (the last run {})", ToString(s));
  } else {
    const std::string settings_now =
        sessions::StateToJson({wb_->design(), wb_->settings(), {}, {}})["optimizer"].dump();
    if (!(wb_->design() == optimizer_design_)) {
      why = "from the design on screen (it was changed while paused)";
    } else if (settings_now != optimizer_settings_) {
      why = "with the new settings, from the design on screen (changed while paused)";
    } else if (wb_->problem() != optimizer_problem_) {
      why = "with the new constraint settings, from the design on screen (changed while paused)";
    }
  }
  const bool restart = !opt.prepared() || !why.empty();
  if (restart) PrepareOptimizer("");
  if (key == U'n') {
    opt.Step();
    Info(why.empty() ? std::string("optimizer: one iteration") : "optimizer: one iteration " + why);
  } else {
    opt.Run();
    Info(why.empty() ? std::string("optimizer: running (r pauses, x stops)")
                     : "optimizer: running " + why + "; r pauses, x stops");
  }
}

OptimizerView Controller::OptimizerPanel() const {
  OptimizerDriver& opt = *services_.optimizer;
  const OptimizerSettings& st = wb_->settings();
  OptimizerView o;
  o.available = opt.available();
  o.algorithm = std::string(ToString(st.algorithm));
  o.roll_gradient = std::string(ToString(st.roll_quickness_gradient));
  o.pitch_gradient = std::string(ToString(st.pitch_quickness_gradient));
  o.gradient_description = std::string(rotorhq::Describe(st.roll_quickness_gradient));
  if (st.fit_weighting != FitWeighting::kPerPoint && UsesTransferFunctionFits(st)) {
    o.gradient_description += fmt::format(", fits weighted {}", ToString(st.fit_weighting));
  }
  if (st.effort_gradient != EffortGradient::kNonlinear) {
    o.gradient_description += fmt::format(", effort gradient {}", ToString(st.effort_gradient));
  }
  o.max_iterations = st.max_iterations;
  for (const auto& rec : wb_->history()) {
    if (rec.kind != "iteration" && rec.kind != "rejected") continue;
    // The counts of the records are the session's (the driver continues them across runs).
    o.function_evaluations = std::max(o.function_evaluations, rec.function_evaluations);
    o.gradient_evaluations = std::max(o.gradient_evaluations, rec.gradient_evaluations);
    if (rec.kind != "iteration") continue;
    o.iteration = std::max(o.iteration, rec.k);
    if (rec.accepted) o.objective_history.push_back(rec.objective);
  }
  o.in_run = opt.prepared() && !HasEnded(opt.state());
  o.run_iteration = std::max(0, o.iteration - run_start_k_);
  o.state = opt.available() ? std::string(ToString(opt.state())) : "unavailable";
  // The design-margin search runs its own optimizations: the header says so, not "idle".
  if (MarginSearchRunning()) o.state = "margin search";
  o.status = optimizer_status_;
  return o;
}

}  // namespace rotorhq::ui
