// The model's right-hand side with jets (core/model/scalar.hpp) against the double model: the same
// values to round-off, and derivatives that agree with central finite differences of the double
// model at random states, controls and designs.
#include <gtest/gtest.h>

#include <random>

#include "core/analysis/simulate.hpp"
#include "core/analysis/trim.hpp"
#include "core/design/design_model.hpp"
#include "core/model/helicopter.hpp"

namespace rotorhq {
namespace {

// A random state near hover trim: every state moved by a physically sized amount.
StateVector RandomState(std::mt19937& g, const StateVector& trim) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  StateVector x = trim;
  for (int i = 0; i < kNumStates; ++i) {
    const auto& info = StateTable()[static_cast<std::size_t>(i)];
    const double scale = info.group == StateGroup::kInflow ? 0.005
                         : info.unit == "rad"              ? 0.05
                         : info.unit == "m/s"              ? 2.0
                                                           : 0.3;
    x[i] += scale * u(g);
  }
  return x;
}

// Relative agreement of a jet derivative with a Richardson-extrapolated central difference,
// measured against the larger of the two and 0.1 % of the whole Jacobian column's scale (entries
// that are nearly zero are judged by their absolute error: the differences' round-off is there).
double RelativeError(double exact, double fd, double column_scale) {
  return std::abs(exact - fd) / std::max({std::abs(exact), std::abs(fd), 1e-3 * column_scale});
}

// (4 D(h/2) - D(h)) / 3 of the central difference D of f at step h.
template <class F>
StateVector Richardson(const F& f, double h) {
  auto central = [&](double s) { return StateVector((f(s) - f(-s)) / (2 * s)); };
  return (4.0 * central(h / 2) - central(h)) / 3.0;
}

struct Setup {
  Design design = DefaultDesign();
  ModelParameters m = BuildModelParameters(Aircraft{}, DefaultDesign());
  TrimResult trim = Trim(m, FlightCondition{});
};
const Setup& S() {
  static const Setup s;
  return s;
}

TEST(AutoDiffModel, JetValuesAreTheDoubleModels) {
  std::mt19937 g(7);
  const TrimReference ref = S().trim.Reference();
  for (int trial = 0; trial < 5; ++trial) {
    const StateVector x = RandomState(g, S().trim.state);
    const PilotInputs pilot{0.05, -0.03, 0.01, 0.1};
    const double psi = 0.37 * trial;
    const StateVector f = ClosedLoopDerivatives(S().m, ref, x, pilot, psi);
    StateVectorT<DesignJet> xj;
    for (int k = 0; k < kNumStates; ++k) xj[k] = DesignJet(x[k]);
    const TrimReferenceT<DesignJet> rj = CastReference<DesignJet>(ref);
    const StateVectorT<DesignJet> fj = ClosedLoopDerivativesT<DesignJet>(
        S().m, SeededDesignParameters(S().design), rj, xj, CastPilot<DesignJet>(pilot), psi);
    // The same operations, though not always in the same order (Eigen vectorizes the double
    // model's small products): equal to round-off.
    for (int k = 0; k < kNumStates; ++k)
      EXPECT_NEAR(fj[k].value(), f[k], 1e-12 * std::max(1.0, std::abs(f[k]))) << "state " << k;
  }
}

TEST(AutoDiffModel, StateJacobianAgreesWithCentralDifferencesAtRandomStates) {
  std::mt19937 g(11);
  const TrimReference ref = S().trim.Reference();
  double worst = 0.0;
  for (int trial = 0; trial < 4; ++trial) {
    const StateVector x = RandomState(g, S().trim.state);
    const PilotInputs pilot{0.02 * trial, -0.01, 0.0, 0.05};
    const double psi = 1.1 * trial + 0.2;
    const Eigen::MatrixXd J = ClosedLoopJacobian(S().m, ref, x, pilot, psi);
    for (int l = 0; l < kNumStates; ++l) {
      const double h = 1e-4 * std::max(1.0, std::abs(x[l]));
      const StateVector fd = Richardson(
          [&](double s) {
            StateVector xs = x;
            xs[l] += s;
            return ClosedLoopDerivatives(S().m, ref, xs, pilot, psi);
          },
          h);
      const double scale = fd.cwiseAbs().maxCoeff();
      for (int k = 0; k < kNumStates; ++k)
        worst = std::max(worst, RelativeError(J(k, l), fd[k], scale));
    }
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(AutoDiffModel, DesignDerivativesAgreeWithCentralDifferencesOfTheModel) {
  std::mt19937 g(5);
  const TrimReference ref = S().trim.Reference();
  const StateVector x = RandomState(g, S().trim.state);
  const PilotInputs pilot{0.03, 0.02, 0.0, 0.0};
  const double psi = 0.9;
  StateVectorT<DesignJet> xj;
  for (int k = 0; k < kNumStates; ++k) xj[k] = DesignJet(x[k], Eigen::Matrix<double, 10, 1>::Zero());
  const TrimReferenceT<DesignJet> rj = CastReference<DesignJet>(ref);
  const StateVectorT<DesignJet> fj = ClosedLoopDerivativesT<DesignJet>(
      S().m, SeededDesignParameters(S().design), rj, xj, CastPilot<DesignJet>(pilot), psi);
  double worst = 0.0;
  for (int i = 0; i < kNumDesignVariables; ++i) {
    const double h = 1e-3 * std::abs(S().design[i]) + 1e-6;
    // The dampers follow the springs (BuildModelParameters), so they move in the difference too.
    const StateVector fd = Richardson(
        [&](double s) {
          Design ds = S().design;
          ds[i] += s;
          return ClosedLoopDerivatives(BuildModelParameters(Aircraft{}, ds), ref, x, pilot, psi);
        },
        h);
    const double scale = fd.cwiseAbs().maxCoeff();
    for (int k = 0; k < kNumStates; ++k)
      worst = std::max(worst, RelativeError(fj[k].derivatives()(i), fd[k], scale));
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(AutoDiffModel, TrimSensitivitiesAgreeWithCentralDifferencesOfTheTrim) {
  const TrimSensitivity ts =
      TrimSensitivities(S().m, SeededDesignParameters(S().design), S().trim);
  ASSERT_TRUE(ts.ok) << ts.message;
  // The FCS does not act in trim: only the rotor's springs and coupling move it.
  for (int i : {kGainRoll, kGainPitchRate, kRollPole, kYawPole})
    EXPECT_EQ(ts.state.col(i).cwiseAbs().maxCoeff(), 0.0) << i;
  TrimOptions tight;
  tight.tolerance = 1e-12;
  for (int i : {kFlapStiffness, kLagStiffness, kCoupling}) {
    const double h = 1e-4 * std::abs(S().design[i]);
    Design dp = S().design, dm = S().design;
    dp[i] += h;
    dm[i] -= h;
    const TrimResult tp = Trim(BuildModelParameters(Aircraft{}, dp), FlightCondition{}, tight);
    const TrimResult tm = Trim(BuildModelParameters(Aircraft{}, dm), FlightCondition{}, tight);
    ASSERT_TRUE(tp.converged() && tm.converged());
    const StateVector fd = (tp.state - tm.state) / (2 * h);
    const double scale = fd.cwiseAbs().maxCoeff();
    ASSERT_GT(scale, 0.0);
    for (int k = 0; k < kNumStates; ++k)
      EXPECT_LT(RelativeError(ts.state(k, i), fd[k], scale), 1e-4) << "variable " << i << " state " << k;
    const double fd_theta0 = (tp.controls.theta0 - tm.controls.theta0) / (2 * h);
    EXPECT_NEAR(ts.controls(0, i), fd_theta0, 1e-4 * std::abs(fd_theta0) + 1e-12);
  }
}

}  // namespace
}  // namespace rotorhq
