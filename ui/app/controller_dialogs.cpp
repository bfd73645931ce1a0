// The controller's prompts (a value, save as, open) and yes/no questions: their keys and what
// they show.
#include <fmt/format.h>

#include "ui/app/controller.hpp"
#include "ui/app/controller_support.hpp"
#include "ui/render/format.hpp"

namespace rotorhq::ui {

using namespace controller_support;

PromptView Controller::PromptPanel() const {
  PromptView p;
  if (!prompt_) return p;
  p.active = true;
  p.text = prompt_->text;
  p.error = prompt_->error;
  p.error_short = prompt_->error_short;
  if (prompt_->kind == PromptKind::kValue) {
    const auto& info = DesignTable()[static_cast<std::size_t>(prompt_->var)];
    const auto i = static_cast<std::size_t>(prompt_->var);
    p.label = fmt::format("{} [{}] =", info.link, info.unit);
    p.hint = fmt::format("{} .. {}, now {}; Enter accepts, Esc cancels",
                         FormatShort(wb_->document().bounds.lower[i], 4),
                         FormatShort(wb_->document().bounds.upper[i], 4),
                         FormatValue(wb_->design()[prompt_->var]));
  } else if (prompt_->kind == PromptKind::kMargin) {
    p.label = "design margin [%] =";
    p.hint = fmt::format("0 .. {} % of the Level 1-2 width, now {} %; Enter accepts, Esc cancels",
                         FormatShort(100 * kMaxDesignMargin, 3),
                         FormatShort(100 * wb_->problem()->settings.constraints.design_margin, 3));
  } else if (prompt_->kind == PromptKind::kSaveAs) {
    p.label = "save as:";
    p.hint = "Enter saves, Esc cancels";
  } else if (prompt_->kind == PromptKind::kReport) {
    p.label = "HTML report:";
    p.hint = "file to write (a report there is replaced); Enter writes, Esc cancels";
  } else {
    p.label = "open:";
    p.hint = "session file; Enter opens, Esc cancels";
  }
  return p;
}

ConfirmView Controller::ConfirmPanel() const {
  ConfirmView c;
  if (!confirm_) return c;
  c.active = true;
  const std::string journal_note =
      read_only_ || wb_->path().empty()
          ? std::string()
          : fmt::format(" (the journal is kept as '{}.journal.discarded')", wb_->path());
  switch (*confirm_) {
    case ConfirmKind::kQuit:
      c.question = fmt::format("Unsaved changes: quitting without saving loses {}{}.",
                               UnsavedSummary(), journal_note);
      c.choices = "y quit without saving · s save and quit · n stay";
      break;
    case ConfirmKind::kOpen:
      c.question = fmt::format("Unsaved changes: opening another file loses {}{}.",
                               UnsavedSummary(), journal_note);
      c.choices = "y discard them and open another file · n stay";
      break;
    case ConfirmKind::kReplace:
      c.question = fmt::format(
          "'{}' is another session file: replace it? Its contents are kept as '{}.replaced.bak'.",
          confirm_path_, confirm_path_);
      c.choices = "y replace it · n choose another name";
      break;
    case ConfirmKind::kLocked:
      // At start the session itself is held (cancel quits); after o, the file to open.
      c.question = fmt::format(
          "'{}' is in use by {}. Read-only: view and try things here, nothing is saved to it{}.",
          confirm_path_, confirm_holder_, locked_at_start_ ? " (S saves a copy)" : "");
      c.choices =
          locked_at_start_ ? "r open read-only · q cancel" : "r open it read-only · n stay here";
      break;
  }
  return c;
}

void Controller::HandleConfirmKey(const Key& key) {
  const ConfirmKind kind = *confirm_;
  const bool cancel = key.Is(U'n') || key.Is(U'N') || key.code == Key::Code::kEscape ||
                      key.Is(kCtrlC) || (key.Is(U'q') && kind != ConfirmKind::kQuit);
  switch (kind) {
    case ConfirmKind::kLocked:
      if (key.Is(U'r') || key.Is(U'R')) {
        confirm_.reset();
        if (!locked_at_start_) {
          Open(confirm_path_, /*read_only=*/true);
          return;
        }
        Warn(fmt::format("read-only: nothing is saved to '{}' (S saves a copy); it is in use by {}",
                         wb_->path(), lock_holder_));
      } else if (cancel) {
        confirm_.reset();
        if (locked_at_start_)
          quit_ = true;
        else
          Info("cancelled");
      }
      return;
    case ConfirmKind::kReplace:
      if (key.Is(U'y') || key.Is(U'Y')) {
        confirm_.reset();
        const bool then_quit = quit_after_save_;
        quit_after_save_ = false;
        Save(confirm_path_, then_quit);
      } else if (cancel) {
        confirm_.reset();
        prompt_ = Prompt{PromptKind::kSaveAs, 0, confirm_path_, "choose another name", ""};
      }
      return;
    case ConfirmKind::kQuit:
      if (key.Is(U'y') || key.Is(U'Y')) {
        confirm_.reset();
        Quit(true);
      } else if (key.Is(U's') || key.Is(U'S')) {
        confirm_.reset();
        if (wb_->path().empty() || read_only_) {
          prompt_ = Prompt{PromptKind::kSaveAs, 0, "",
                           "choose a file; the workbench quits after saving", ""};
          quit_after_save_ = true;
          return;
        }
        Save(wb_->path(), true);
      } else if (cancel || key.Is(U'q')) {
        confirm_.reset();
        Info("cancelled");
      }
      return;
    case ConfirmKind::kOpen:
      if (key.Is(U'y') || key.Is(U'Y')) {
        confirm_.reset();
        discard_on_open_ = true;
        prompt_ = Prompt{PromptKind::kOpen, 0, "", "", ""};
      } else if (cancel) {
        confirm_.reset();
        Info("cancelled");
      }
      return;
  }
}

void Controller::HandlePromptKey(const Key& key) {
  Prompt& p = *prompt_;
  using C = Key::Code;
  if (key.code == C::kEscape || key.Is(kCtrlC)) {
    prompt_.reset();
    quit_after_save_ = false;
    discard_on_open_ = false;
    Info("cancelled");
    return;
  }
  if (key.code == C::kEnter) {
    SubmitPrompt();
    return;
  }
  if (key.code == C::kBackspace || key.code == C::kDelete) {
    PopCodePoint(p.text);
    p.error.clear();
    p.error_short.clear();
    return;
  }
  if (key.code != C::kChar) return;
  if (key.ch == kCtrlU) {
    p.text.clear();
    return;
  }
  if (key.ch < 0x20 || key.ch == 0x7f) return;
  if (p.text.size() < 512) AppendUtf8(p.text, key.ch);
  p.error.clear();
  p.error_short.clear();
}

void Controller::SubmitPrompt() {
  Prompt p = *prompt_;
  auto refuse = [&](std::string error, std::string error_short) {
    prompt_->error = error;
    prompt_->error_short = std::move(error_short);
    // Kept whole in the log: the status line may have room for the short form only.
    log_.push_back({TimeOfDay(), Severity::kWarning, std::move(error)});
    if (log_.size() > kLogSize) log_.erase(log_.begin());
  };
  const bool file_prompt =
      p.kind == PromptKind::kSaveAs || p.kind == PromptKind::kOpen || p.kind == PromptKind::kReport;
  if (file_prompt && p.text.empty()) {
    prompt_->error = "type a file name (Esc cancels)";
    return;
  }
  switch (p.kind) {
    case PromptKind::kValue: {
      const ParsedNumber parsed = ParseNumber(p.text);
      if (!parsed.value) {
        refuse(parsed.error, parsed.error);
        return;
      }
      const double v = *parsed.value;
      const auto i = static_cast<std::size_t>(p.var);
      const double lo = wb_->document().bounds.lower[i], hi = wb_->document().bounds.upper[i];
      if (auto err = wb_->SetValue(p.var, v)) {
        refuse(*err, v < lo || v > hi
                         ? fmt::format("outside {} .. {}", FormatShort(lo, 4), FormatShort(hi, 4))
                         : std::string("refused (l shows why)"));
        return;
      }
      prompt_.reset();
      last_edit_ = fmt::format("{} = {}", VarName(p.var), FormatValue(v));
      Info(fmt::format("{} set to {}", VarName(p.var), FormatValue(v)));
      return;
    }
    case PromptKind::kMargin: {
      if (auto err = SubmitMargin(p.text)) {
        refuse(*err, ParseNumber(p.text).value
                         ? fmt::format("0 .. {} %", FormatShort(100 * kMaxDesignMargin, 3))
                         : *err);
        return;
      }
      prompt_.reset();
      return;
    }
    case PromptKind::kSaveAs: {
      const bool then_quit = quit_after_save_;
      if (p.text != wb_->path() && services_.store->Exists(p.text)) {
        prompt_.reset();
        confirm_path_ = p.text;
        confirm_ = ConfirmKind::kReplace;  // quit_after_save_ stays for the answer
        return;
      }
      prompt_.reset();
      quit_after_save_ = false;
      Save(p.text, then_quit);
      return;
    }
    case PromptKind::kReport:
      prompt_.reset();
      StartReport(p.text);
      return;
    case PromptKind::kOpen:
      prompt_.reset();
      TryOpen(p.text);
      return;
  }
}

}  // namespace rotorhq::ui
