#include "core/analysis/reduce.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "core/analysis/frequency_response.hpp"
#include "tests/core/support/random_models.hpp"

namespace rotorhq {
namespace {

using Complex = std::complex<double>;

Eigen::MatrixXcd TransferMatrix(const LinearModel& m, double w) {
  const Eigen::Index n = m.A.rows();
  const Eigen::MatrixXcd jw_minus_a =
      Complex(0.0, w) * Eigen::MatrixXcd::Identity(n, n) - m.A.cast<Complex>();
  return m.C.cast<Complex>() * jw_minus_a.fullPivLu().solve(m.B.cast<Complex>()) +
         m.D.cast<Complex>();
}

Eigen::MatrixXd DcGain(const LinearModel& m) { return m.D - m.C * m.A.fullPivLu().solve(m.B); }

TEST(Condense, HandComputedEquation9InTheGivenOrder) {
  LinearModel m;
  m.A = (Eigen::MatrixXd(3, 3) << -1, 2, 0, 0, -4, 1, 1, 0, -2).finished();
  m.B = (Eigen::MatrixXd(3, 1) << 1, 2, 3).finished();
  m.C = (Eigen::MatrixXd(1, 3) << 1, 1, 1).finished();
  m.D = Eigen::MatrixXd::Zero(1, 1);
  m.states = {{"a", "rad"}, {"b", "rad/s"}, {"c", "m"}};
  m.inputs = {{"u", "rad"}};
  m.outputs = {{"y", "rad"}};
  // Condensing state 1: x1 = (x2 + 2u)/4, worked by hand.
  const LinearModel r = Condense(m, {2, 0});
  const Eigen::MatrixXd a1 = (Eigen::MatrixXd(2, 2) << -2, 1, 0.5, -1).finished();
  const Eigen::MatrixXd b1 = (Eigen::MatrixXd(2, 1) << 3, 2).finished();
  const Eigen::MatrixXd c1 = (Eigen::MatrixXd(1, 2) << 1.25, 1).finished();
  EXPECT_LT((r.A - a1).norm(), 1e-15);
  EXPECT_LT((r.B - b1).norm(), 1e-15);
  EXPECT_LT((r.C - c1).norm(), 1e-15);
  EXPECT_NEAR(r.D(0, 0), 0.5, 1e-15);
  ASSERT_EQ(r.states.size(), 2u);
  EXPECT_EQ(r.states[0].name, "c");
  EXPECT_EQ(r.states[1].name, "a");
  EXPECT_EQ(r.inputs[0].name, "u");
  EXPECT_EQ(r.outputs[0].name, "y");
}

TEST(Condense, DecoupledCondensedStatesLeaveTheResponseExactlyUnchanged) {
  // A_RC = 0 and C_C = 0: the condensed states are driven but feed nothing back, so the kept
  // dynamics and outputs are exactly those of the full model.
  std::mt19937 rng(3);
  LinearModel m = testing::RandomStableModel(8, 2, 2, rng, 0.5);
  const std::vector<int> keep = {5, 1, 6};
  for (int i : keep)
    for (int j = 0; j < 8; ++j)
      if (std::find(keep.begin(), keep.end(), j) == keep.end()) m.A(i, j) = 0.0;
  for (int j = 0; j < 8; ++j)
    if (std::find(keep.begin(), keep.end(), j) == keep.end()) m.C.col(j).setZero();
  const LinearModel r = Condense(m, keep);
  for (double w : {0.0, 0.1, 1.0, 7.0, 100.0}) {
    EXPECT_LT((TransferMatrix(r, w) - TransferMatrix(m, w)).norm(),
              1e-12 * TransferMatrix(m, w).norm());
  }
}

// Kept roll-like dynamics with states whose equations are eps * x_C' = A_CR x_R + A_CC x_C + B_C u.
LinearModel FastStateModel(double eps) {
  LinearModel m;
  m.A = Eigen::MatrixXd::Zero(4, 4);
  m.A.topRows(2) << -1.0, 0.5, 2.0, 0.0,  //
      -3.0, -0.8, 0.0, 1.5;
  m.A.bottomRows(2) << 1.0, 0.0, -2.0, 0.5,  //
      0.0, 2.0, -0.3, -1.0;
  m.A.bottomRows(2) /= eps;
  m.B = (Eigen::MatrixXd(4, 1) << 0.5, 0.0, 1.0 / eps, -2.0 / eps).finished();
  m.C = (Eigen::MatrixXd(2, 4) << 1, 0, 0, 0, 0, 1, 1, 0).finished();
  m.D = Eigen::MatrixXd::Zero(2, 1);
  return m;
}

TEST(Condense, FastStatesThatAreAlgebraicInTheLimitAreReproduced) {
  // The condensed model does not depend on eps (the 1/eps cancels in A_CC^-1 A_CR), and the full
  // model converges to it linearly in eps: the condensed states are exactly algebraic in the limit.
  const LinearModel r1 = Condense(FastStateModel(1e-3), {0, 1});
  const LinearModel r2 = Condense(FastStateModel(1e-9), {0, 1});
  EXPECT_LT((r1.A - r2.A).norm(), 1e-12);
  EXPECT_LT((r1.B - r2.B).norm(), 1e-12);
  EXPECT_LT((r1.C - r2.C).norm(), 1e-12);
  EXPECT_LT((r1.D - r2.D).norm(), 1e-12);
  for (double w : {0.1, 1.0, 5.0}) {
    const double err_3 = (TransferMatrix(FastStateModel(1e-3), w) - TransferMatrix(r1, w)).norm();
    const double err_6 = (TransferMatrix(FastStateModel(1e-6), w) - TransferMatrix(r1, w)).norm();
    const double scale = TransferMatrix(r1, w).norm();
    EXPECT_LT(err_6, 1e-5 * scale) << w;
    EXPECT_GT(err_3, 0.0);
    EXPECT_NEAR(err_3 / err_6, 1000.0, 50.0) << "error must scale with eps at w = " << w;
  }
}

TEST(Condense, PreservesDcGainOnRandomModels) {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 25; ++trial) {
    const int n = 6 + trial % 10;
    const LinearModel m = testing::RandomStableModel(n, 2, 3, rng, 0.2);
    std::vector<int> perm(static_cast<std::size_t>(n));
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    const int keep_count = 1 + static_cast<int>(rng() % static_cast<unsigned>(n - 1));
    const std::vector<int> keep(perm.begin(), perm.begin() + keep_count);
    const LinearModel r = Condense(m, keep);
    EXPECT_EQ(r.NumStates(), keep_count);
    const Eigen::MatrixXd g_full = DcGain(m);
    EXPECT_LT((DcGain(r) - g_full).norm(), 1e-9 * std::max(1.0, g_full.norm()))
        << "trial " << trial;
  }
}

TEST(Condense, KeepingEveryStateOnlyPermutes) {
  std::mt19937 rng(5);
  const LinearModel m = testing::RandomStableModel(5, 1, 1, rng);
  const LinearModel r = Condense(m, {4, 3, 2, 1, 0});
  EXPECT_EQ(r.A(0, 0), m.A(4, 4));
  EXPECT_EQ(r.A(0, 4), m.A(4, 0));
  const FrequencyResponseEvaluator gm(m, 0, 0), gr(r, 0, 0);
  EXPECT_LT(std::abs(gm.Evaluate(1.3) - gr.Evaluate(1.3)), 1e-12 * std::abs(gm.Evaluate(1.3)));
}

TEST(Condense, SingularCondensedBlockIsAClearError) {
  LinearModel m;
  // State 2 and 3 form a pure double integrator driven by state 0: A_CC = [[0,1],[0,0]] is
  // singular.
  m.A = (Eigen::MatrixXd(4, 4) << -1, 0, 0, 0,  //
         0, -2, 1, 0,                           //
         0, 0, 0, 1,                            //
         1, 0, 0, 0)
            .finished();
  m.B = Eigen::MatrixXd::Ones(4, 1);
  m.C = Eigen::MatrixXd::Ones(1, 4);
  m.D = Eigen::MatrixXd::Zero(1, 1);
  try {
    Condense(m, {0, 1});
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("singular"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[2, 3]"), std::string::npos) << e.what();
  }
}

TEST(Condense, RejectsBadKeepLists) {
  std::mt19937 rng(1);
  const LinearModel m = testing::RandomStableModel(4, 1, 1, rng);
  EXPECT_THROW(Condense(m, {}), std::invalid_argument);
  EXPECT_THROW(Condense(m, {0, 4}), std::invalid_argument);
  EXPECT_THROW(Condense(m, {-1}), std::invalid_argument);
  EXPECT_THROW(Condense(m, {1, 1}), std::invalid_argument);
}

// One kept state x, a fast removed state f (time constant eps) and a slow one s (rate sigma), the
// analogue of p with the rotor and with u, v:
//   x' = -x + a f + b s + u,   eps f' = -f + c x + d u,   s' = -sigma s + e x,
// outputs y = [x, f, s]. Residualizing f and holding s at trim gives, in closed form,
//   f = c x + d u, s = 0:  x' = (-1 + a c) x + (1 + a d) u,  y = [1, c, 0] x + [0, d, 0] u,
// while Eq. (9) for both sets s = e x / sigma as well, which grows without bound as sigma -> 0.
constexpr double kA = 0.7, kB = 2.0, kC = -0.4, kD = 0.3, kE = 1.5;
LinearModel SlowFastModel(double eps, double sigma) {
  LinearModel m;
  m.A = (Eigen::MatrixXd(3, 3) << -1, kA, kB,  //
         kC / eps, -1 / eps, 0,                //
         kE, 0, -sigma)
            .finished();
  m.B = (Eigen::MatrixXd(3, 1) << 1, kD / eps, 0).finished();
  m.C = Eigen::MatrixXd::Identity(3, 3);
  m.D = Eigen::MatrixXd::Zero(3, 1);
  return m;
}

TEST(CondenseTwoTimeScale, ResidualizesTheFastStateAndHoldsTheSlowOneAtTrim) {
  const LinearModel m = SlowFastModel(1e-2, 2e-3);
  const double split = SlowModeSplitRadius(m, {0}, 0.25);
  // The removed block's eigenvalues are -100 and -0.002: the split is their geometric middle.
  EXPECT_NEAR(split, std::sqrt(100.0 * 2e-3), 1e-9);
  const TwoTimeScaleCondensation r = CondenseTwoTimeScale(m, {0}, split);
  ASSERT_EQ(r.slow_eigenvalues.size(), 1u);
  EXPECT_NEAR(r.slow_eigenvalues[0].real(), -2e-3, 1e-12);
  EXPECT_EQ(r.residualized_modes, 1);
  EXPECT_NEAR(r.model.A(0, 0), -1 + kA * kC, 1e-12);
  EXPECT_NEAR(r.model.B(0, 0), 1 + kA * kD, 1e-12);
  EXPECT_NEAR(r.model.C(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(r.model.C(1, 0), kC, 1e-12);
  EXPECT_NEAR(r.model.C(2, 0), 0.0, 1e-12);
  EXPECT_NEAR(r.model.D(1, 0), kD, 1e-12);
  EXPECT_NEAR(r.model.D(2, 0), 0.0, 1e-12);
  // Eq. (9) residualizes the slow state too: A_1 = -1 + a c + b e / sigma, here +1500 1/s.
  const LinearModel q = Condense(m, {0});
  EXPECT_NEAR(q.A(0, 0), -1 + kA * kC + kB * kE / 2e-3, 1e-6);
  // No slow mode below the limit: exactly Eq. (9).
  EXPECT_EQ(SlowModeSplitRadius(m, {0}, 1e-3), 0.0);
  const TwoTimeScaleCondensation all = CondenseTwoTimeScale(m, {0}, 0.0);
  EXPECT_LT((all.model.A - q.A).norm(), 1e-12);
  EXPECT_TRUE(all.slow_eigenvalues.empty());
}

TEST(CondenseTwoTimeScale, DoesNotDependOnTheCoordinatesOfTheRemovedStates) {
  // The split is modal: mixing the removed states by any invertible T (so that no state is purely
  // fast or slow) gives the same reduced model, which is the closed form above.
  const LinearModel m = SlowFastModel(1e-2, 2e-3);
  Eigen::MatrixXd t = Eigen::MatrixXd::Identity(3, 3);
  t.block(1, 1, 2, 2) << 1.0, 0.6, -0.8, 1.3;
  LinearModel mixed = m;
  mixed.A = t.inverse() * m.A * t;  // z = T^-1 x: z's removed coordinates mix f and s
  mixed.B = t.inverse() * m.B;
  mixed.C = m.C * t;
  const TwoTimeScaleCondensation r =
      CondenseTwoTimeScale(mixed, {0}, SlowModeSplitRadius(mixed, {0}, 0.25));
  EXPECT_NEAR(r.model.A(0, 0), -1 + kA * kC, 1e-10);
  EXPECT_NEAR(r.model.B(0, 0), 1 + kA * kD, 1e-10);
  EXPECT_NEAR(r.model.C(1, 0), kC, 1e-10);
  EXPECT_NEAR(r.model.C(2, 0), 0.0, 1e-10);
  EXPECT_NEAR(r.model.D(1, 0), kD, 1e-10);
}

TEST(CondenseTwoTimeScale, RepeatedFastEigenvaluesWithoutEigenvectorsAreExact) {
  // A removed block with a Jordan block (repeated pole, one eigenvector) and a slow state: the
  // sign-function projector needs no eigenvectors, and with nothing slow the result is Eq. (9).
  LinearModel m;
  m.A = (Eigen::MatrixXd(4, 4) << -1, 1, 0, 0.5,  //
         0.5, -5, 1, 0,                           //
         0.2, 0, -5, 0,                           //
         1, 0, 0, -1e-3)
            .finished();
  m.B = (Eigen::MatrixXd(4, 1) << 1, 0, 2, 0).finished();
  m.C = Eigen::MatrixXd::Identity(4, 4);
  m.D = Eigen::MatrixXd::Zero(4, 1);
  const TwoTimeScaleCondensation r =
      CondenseTwoTimeScale(m, {0}, SlowModeSplitRadius(m, {0}, 0.25));
  ASSERT_EQ(r.slow_eigenvalues.size(), 1u);
  // Closed form: the slow state is decoupled from the fast ones in A_CC, so holding it drops its
  // row and column, and Eq. (9) on the remaining 3x3 model gives the reference.
  LinearModel dropped;
  dropped.A = m.A.topLeftCorner(3, 3);
  dropped.B = m.B.topRows(3);
  dropped.C = m.C.topLeftCorner(3, 3);
  dropped.D = m.D.topRows(3);
  const LinearModel ref = Condense(dropped, {0});
  EXPECT_LT((r.model.A - ref.A).norm(), 1e-11);
  EXPECT_LT((r.model.B - ref.B).norm(), 1e-11);
  EXPECT_LT((r.model.C.topRows(3) - ref.C).norm(), 1e-11);
  EXPECT_LT(r.model.C.row(3).norm(), 1e-11);
  m.A(3, 3) = -8.0;  // now fast: no slow mode, Eq. (9) exactly
  EXPECT_EQ(SlowModeSplitRadius(m, {0}, 0.25), 0.0);
  EXPECT_LT((CondenseTwoTimeScale(m, {0}, 0.0).model.A - Condense(m, {0}).A).norm(), 1e-12);
}

TEST(CondenseTwoTimeScale, RefusesABadSplitRadius) {
  const LinearModel m = SlowFastModel(1e-2, 0.5);
  EXPECT_THROW(CondenseTwoTimeScale(m, {0}, -1.0), std::invalid_argument);
  EXPECT_THROW(CondenseTwoTimeScale(m, {0}, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace rotorhq
