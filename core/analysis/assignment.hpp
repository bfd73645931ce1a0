#pragma once
/// \file
/// The assignment problem: give each row a distinct column so that the summed score is largest
/// (Kuhn-Munkres / Hungarian method with potentials, O(rows^2 cols)). Used to give each rotor mode
/// group its own eigenvalue (modes.hpp).

#include <Eigen/Dense>
#include <vector>

namespace rotorhq {

/// For a score matrix with rows <= cols (finite entries), the column assigned to each row: distinct
/// columns, sum of score(r, column[r]) maximal. Ties are broken deterministically (the first
/// optimum the method reaches). Throws std::invalid_argument when rows > cols or an entry is not
/// finite.
std::vector<int> MaximumScoreAssignment(const Eigen::MatrixXd& score);

}  // namespace rotorhq
