#include "ui/app/response_overlay.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/analysis/linear_response.hpp"
#include "core/analysis/reduce.hpp"
#include "core/design/gradient.hpp"
#include "core/model/controls.hpp"
#include "core/model/state.hpp"

namespace rotorhq::ui {
namespace {

// Samples of the manoeuvre's input at dt over the manoeuvre's duration, on input `column` of
// `columns`.
Eigen::MatrixXd InputSamples(const ManeuverSettings& ms, int axis, int columns, int column,
                             double dt) {
  const int n = static_cast<int>(std::lround(ms.duration_s / dt)) + 1;
  const StepInput in = ManeuverInput(ms, axis);
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(n, columns);
  for (int k = 0; k < n; ++k) u(k, column) = in.Value(k * dt);
  return u;
}

class LinearizedOverlay final : public ResponseOverlay {
 public:
  std::optional<ModelResponses> Compute(const Problem& problem, const Evaluation& ev,
                                        const OptimizerSettings&) const override {
    if (!ev.ok()) return std::nullopt;
    const LinearModel& cl = ev.linearization.closed_loop;
    if (cl.NumStates() != kNumStates || cl.NumInputs() != kNumPilotInputs ||
        cl.NumOutputs() < kNumStates + 3) {
      return std::nullopt;
    }
    const ManeuverSettings& ms = problem.settings.maneuvers;
    const double dt = 1.0 / ms.sample_rate_hz;
    // The output index of the swashplate control in the closed loop's outputs (states, then
    // controls).
    const int theta1c_out = kNumStates + 1, theta1s_out = kNumStates + 2;
    try {
      const DiscreteLinearModel dm = DiscretizeFirstOrderHold(cl, dt);
      auto run = [&](int axis, int attitude, int rate, int swash) {
        const LinearResponse r =
            SimulateLinearResponse(dm, InputSamples(ms, axis, kNumPilotInputs, axis, dt));
        ManeuverResponse out;
        out.t_s = r.time_s;
        for (int k = 0; k < r.outputs.rows(); ++k) {
          out.attitude_rad.push_back(r.outputs(k, attitude));
          out.rate_rad_s.push_back(r.outputs(k, rate));
          out.swashplate_rad.push_back(r.outputs(k, swash));
        }
        return out;
      };
      ModelResponses m;
      m.label = "linear 34-state";
      m.roll = run(kLateral, kPhi, kP, theta1c_out);
      m.pitch = run(kLongitudinal, kTheta, kQ, theta1s_out);
      return m;
    } catch (const std::exception&) {
      return std::nullopt;  // an unusable linearization just means no overlay
    }
  }
};

class LowOrderOverlay final : public ResponseOverlay {
 public:
  std::optional<ModelResponses> Compute(const Problem& problem, const Evaluation& ev,
                                        const OptimizerSettings& settings) const override {
    if (!ev.ok()) return std::nullopt;
    const GradientMethod roll_m = settings.roll_quickness_gradient,
                         pitch_m = settings.pitch_quickness_gradient;
    const bool roll_full = IsFullModelMethod(roll_m);
    const bool pitch_full = IsFullModelMethod(pitch_m);
    std::optional<ModelResponses> linear;
    if (roll_full || pitch_full) linear = linearized_.Compute(problem, ev, settings);
    ModelResponses out;
    out.label = roll_m == pitch_m ? LabelOf(roll_m) : "low-order models";
    out.roll = roll_full ? Linear(linear, true)
                         : Run(problem, ev, roll_m, kRollQuickness, settings.fit_weighting);
    out.pitch = pitch_full ? Linear(linear, false)
                           : Run(problem, ev, pitch_m, kPitchQuickness, settings.fit_weighting);
    return out;
  }

 private:
  static std::string LabelOf(GradientMethod m) {
    if (IsFullModelMethod(m)) return "linear 34-state";
    return IsTransferFunctionFit(m) ? fmt::format("{} fit", ToString(m))
                                    : fmt::format("{} condensed", ToString(m));
  }

  static ManeuverResponse Linear(const std::optional<ModelResponses>& linear, bool roll) {
    ManeuverResponse r;
    if (linear) r = roll ? linear->roll : linear->pitch;
    r.label = "linear 34-state";
    if (!linear) r.note = "the linearization could not be simulated";
    return r;
  }

  static ManeuverResponse Run(const Problem& problem, const Evaluation& ev, GradientMethod method,
                              std::string_view constraint, FitWeighting weighting) {
    ManeuverResponse out;
    out.label = LabelOf(method);
    const QuicknessLeg leg = LegOf(constraint);
    const ManeuverSettings& ms = problem.settings.maneuvers;
    const double dt = 1.0 / ms.sample_rate_hz;
    const LinearModel& cl = ev.linearization.closed_loop;
    try {
      // The very model the gradient differences (BuildLowOrderModel, as LowOrderChartPoint builds
      // it), simulated here for its curves; a condensation also keeps the swashplate control as a
      // third output (the feed-forward acts on it directly).
      GradientOptions go;
      go.fit.weighting = weighting;
      const bool fit = IsTransferFunctionFit(method);
      const int swash_out = kNumStates + (leg.input == kLateral ? 1 : 2);  // theta1c / theta1s
      const LowOrderModel low = BuildLowOrderModel(
          cl, method, leg, go, nullptr, fit ? std::vector<int>{} : std::vector{swash_out});
      if (!low.ok) {
        out.note = low.message;
        return out;
      }
      const LinearModel& reduced = low.model;
      const int input = low.input;
      const int swash_row = fit ? -1 : 2;
      const LinearResponse r = SimulateLinearResponse(
          reduced, dt, InputSamples(ms, leg.input, reduced.NumInputs(), input, dt));
      out.t_s = r.time_s;
      for (Eigen::Index k = 0; k < r.outputs.rows(); ++k) {
        out.attitude_rad.push_back(r.outputs(k, 0));
        out.rate_rad_s.push_back(r.outputs(k, 1));
        if (swash_row >= 0) out.swashplate_rad.push_back(r.outputs(k, swash_row));
      }
    } catch (const std::exception& e) {
      out.note = e.what();  // an unusable model is a note on the panel, never a crash of the worker
      out.t_s.clear();
      out.attitude_rad.clear();
      out.rate_rad_s.clear();
      out.swashplate_rad.clear();
    }
    return out;
  }

  LinearizedOverlay linearized_;
};

}  // namespace

std::shared_ptr<const ResponseOverlay> MakeLinearizedOverlay() {
  return std::make_shared<LinearizedOverlay>();
}
std::shared_ptr<const ResponseOverlay> MakeLowOrderOverlay() {
  return std::make_shared<LowOrderOverlay>();
}

}  // namespace rotorhq::ui
