#include "core/analysis/assignment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace rotorhq {
namespace {

// Brute force over every injective map of rows into columns.
double BestByEnumeration(const Eigen::MatrixXd& s) {
  std::vector<int> cols(static_cast<std::size_t>(s.cols()));
  std::iota(cols.begin(), cols.end(), 0);
  double best = -1e300;
  do {
    double sum = 0;
    for (int r = 0; r < s.rows(); ++r) sum += s(r, cols[static_cast<std::size_t>(r)]);
    best = std::max(best, sum);
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}

TEST(Assignment, MatchesEnumerationOnRandomMatrices) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 2.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = 1 + trial % 5, cols = rows + (trial / 5) % 3;
    Eigen::MatrixXd s(rows, cols);
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j)
        s(i, j) = (trial % 7 == 0) ? std::round(3 * u(rng)) : u(rng);  // ties too
    }
    const std::vector<int> c = MaximumScoreAssignment(s);
    ASSERT_EQ(c.size(), static_cast<std::size_t>(rows));
    std::vector<int> sorted = c;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end());
    double sum = 0;
    for (int r = 0; r < rows; ++r) {
      ASSERT_GE(c[static_cast<std::size_t>(r)], 0);
      ASSERT_LT(c[static_cast<std::size_t>(r)], cols);
      sum += s(r, c[static_cast<std::size_t>(r)]);
    }
    EXPECT_NEAR(sum, BestByEnumeration(s), 1e-12) << "trial " << trial;
  }
}

TEST(Assignment, RejectsBadInput) {
  EXPECT_THROW(MaximumScoreAssignment(Eigen::MatrixXd::Zero(3, 2)), std::invalid_argument);
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(2, 2);
  s(0, 1) = std::nan("");
  EXPECT_THROW(MaximumScoreAssignment(s), std::invalid_argument);
  EXPECT_TRUE(MaximumScoreAssignment(Eigen::MatrixXd::Zero(0, 3)).empty());
}

}  // namespace
}  // namespace rotorhq
