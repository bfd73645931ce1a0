// The exact derivatives of the closed-loop linearization (jets of jets) against independent
// computations: the matrices against Linearize's central differences, and their design
// derivatives against Richardson-extrapolated central differences of the linearization at
// re-trimmed perturbed designs (tight trims), for rotor, FCS-gain and command-model variables.
#include "core/analysis/linearization_sensitivity.hpp"

#include <gtest/gtest.h>

#include "core/analysis/linearize.hpp"
#include "core/design/design_model.hpp"

namespace rotorhq {
namespace {

struct Setup {
  Design design = DefaultDesign();
  ModelParameters m = BuildModelParameters(Aircraft{}, DefaultDesign());
  TrimResult trim = Trim(m, FlightCondition{}, Tight());
  static TrimOptions Tight() {
    TrimOptions o;
    o.tolerance = 1e-12;
    return o;
  }
};
const Setup& S() {
  static const Setup s;
  return s;
}

// The exact closed loop (no derivatives) of design d, trimmed tightly.
LinearModel ExactClosedLoop(const Design& d) {
  const ModelParameters m = BuildModelParameters(Aircraft{}, d);
  const TrimResult trim = Trim(m, FlightCondition{}, Setup::Tight());
  EXPECT_TRUE(trim.converged()) << trim.message;
  const auto seeded = SeededDesignParameters(d);
  const TrimSensitivity ts = TrimSensitivities(m, seeded, trim);
  const LinearizationSensitivity ls = ClosedLoopLinearizationSensitivity(m, seeded, trim, ts, {});
  EXPECT_TRUE(ls.ok) << ls.message;
  return ls.closed_loop;
}

// Largest difference of a and b relative to the larger of their largest entries.
double MatrixError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const double scale = std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff());
  return scale == 0.0 ? 0.0 : (a - b).cwiseAbs().maxCoeff() / scale;
}

// Largest relative difference over the columns of a and b (each column judged on its own scale,
// so that the small rotor-state columns count as much as the large ones).
double ColumnError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  double worst = 0.0;
  for (Eigen::Index c = 0; c < a.cols(); ++c) {
    const double scale = std::max(a.col(c).cwiseAbs().maxCoeff(), b.col(c).cwiseAbs().maxCoeff());
    if (scale > 0.0) worst = std::max(worst, (a.col(c) - b.col(c)).cwiseAbs().maxCoeff() / scale);
  }
  return worst;
}

TEST(LinearizationSensitivity, MatricesAgreeWithLinearizesCentralDifferences) {
  const auto seeded = SeededDesignParameters(S().design);
  const TrimSensitivity ts = TrimSensitivities(S().m, seeded, S().trim);
  ASSERT_TRUE(ts.ok) << ts.message;
  const LinearizationSensitivity ls =
      ClosedLoopLinearizationSensitivity(S().m, seeded, S().trim, ts, {kFlapStiffness});
  ASSERT_TRUE(ls.ok) << ls.message;
  const LinearModel fd = Linearize(S().m, S().trim).closed_loop;
  EXPECT_LT(ColumnError(ls.closed_loop.A, fd.A), 1e-5);
  EXPECT_LT(ColumnError(ls.closed_loop.B, fd.B), 1e-6);
  EXPECT_LT(MatrixError(ls.closed_loop.C, fd.C), 1e-8);
  EXPECT_LT(MatrixError(ls.closed_loop.D, fd.D), 1e-8);
  ASSERT_EQ(ls.closed_loop.outputs.size(), fd.outputs.size());
  EXPECT_EQ(ls.closed_loop.outputs.back().name, fd.outputs.back().name);
}

TEST(LinearizationSensitivity, DerivativesAgreeWithDifferencesOfRetrimmedLinearizations) {
  const std::vector<int> vars = {kFlapStiffness, kLagStiffness, kCoupling, kGainRoll, kRollPole,
                                 kPitchPole, kGainPitchRate};
  const auto seeded = SeededDesignParameters(S().design);
  const TrimSensitivity ts = TrimSensitivities(S().m, seeded, S().trim);
  ASSERT_TRUE(ts.ok) << ts.message;
  const LinearizationSensitivity ls =
      ClosedLoopLinearizationSensitivity(S().m, seeded, S().trim, ts, vars, 0, 2);
  ASSERT_TRUE(ls.ok) << ls.message;
  ASSERT_EQ(ls.derivatives.size(), vars.size());
  for (std::size_t k = 0; k < vars.size(); ++k) {
    const int i = vars[k];
    const double h = 2e-4 * std::abs(S().design[i]);
    auto central = [&](double s) {
      Design dp = S().design, dm = S().design;
      dp[i] += s;
      dm[i] -= s;
      const LinearModel p = ExactClosedLoop(dp), m = ExactClosedLoop(dm);
      LinearModel d;
      d.A = (p.A - m.A) / (2 * s);
      d.B = (p.B - m.B) / (2 * s);
      d.C = (p.C - m.C) / (2 * s);
      d.D = (p.D - m.D) / (2 * s);
      return d;
    };
    const LinearModel d1 = central(h), d2 = central(h / 2);
    const Eigen::MatrixXd dA = (4.0 * d2.A - d1.A) / 3.0, dB = (4.0 * d2.B - d1.B) / 3.0;
    const Eigen::MatrixXd dC = (4.0 * d2.C - d1.C) / 3.0;
    const LinearModel& exact = ls.derivatives[k];
    // Judged against the whole matrix's scale (entries far below it are round-off in the
    // differences); the derivative is not zero for any of these variables.
    ASSERT_GT(exact.A.cwiseAbs().maxCoeff(), 0.0) << i;
    EXPECT_LT(MatrixError(exact.A, dA), 1e-7) << "variable " << i;
    EXPECT_LT(MatrixError(exact.B, dB), 1e-7) << "variable " << i;
    EXPECT_LT(MatrixError(exact.C, dC), 1e-7) << "variable " << i;
  }
}

}  // namespace
}  // namespace rotorhq
