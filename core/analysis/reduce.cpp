#include "core/analysis/reduce.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rotorhq {
namespace {

// The blocks of Eq. (8) for the kept states (in the given order) and the others (in model order).
struct Partition {
  std::vector<int> keep, cond;
  Eigen::MatrixXd a_rr, a_rc, a_cr, a_cc, b_r, b_c, c_r, c_c;
};

Partition Split(const LinearModel& model, const std::vector<int>& keep_indices) {
  ValidateLinearModel(model);
  const int n = model.NumStates();
  if (keep_indices.empty()) {
    throw std::invalid_argument(
        "Condensation needs at least one state to keep, but the keep list is empty.");
  }
  std::vector<bool> kept(static_cast<std::size_t>(n), false);
  for (int k : keep_indices) {
    if (k < 0 || k >= n) {
      throw std::invalid_argument(fmt::format(
          "State index {} in the keep list is out of range: the model has {} states (0-based).", k,
          n));
    }
    if (kept[static_cast<std::size_t>(k)]) {
      throw std::invalid_argument(
          fmt::format("State index {} appears more than once in the keep list.", k));
    }
    kept[static_cast<std::size_t>(k)] = true;
  }
  Partition p;
  p.keep = keep_indices;
  for (int i = 0; i < n; ++i)
    if (!kept[static_cast<std::size_t>(i)]) p.cond.push_back(i);
  auto rows = [](const Eigen::MatrixXd& x, const std::vector<int>& idx) {
    Eigen::MatrixXd out(static_cast<Eigen::Index>(idx.size()), x.cols());
    for (std::size_t i = 0; i < idx.size(); ++i)
      out.row(static_cast<Eigen::Index>(i)) = x.row(idx[i]);
    return out;
  };
  auto cols = [](const Eigen::MatrixXd& x, const std::vector<int>& idx) {
    Eigen::MatrixXd out(x.rows(), static_cast<Eigen::Index>(idx.size()));
    for (std::size_t i = 0; i < idx.size(); ++i)
      out.col(static_cast<Eigen::Index>(i)) = x.col(idx[i]);
    return out;
  };
  const Eigen::MatrixXd a_r = rows(model.A, p.keep);
  const Eigen::MatrixXd a_c = rows(model.A, p.cond);
  p.a_rr = cols(a_r, p.keep);
  p.a_rc = cols(a_r, p.cond);
  p.a_cr = cols(a_c, p.keep);
  p.a_cc = cols(a_c, p.cond);
  p.b_r = rows(model.B, p.keep);
  p.b_c = rows(model.B, p.cond);
  p.c_r = cols(model.C, p.keep);
  p.c_c = cols(model.C, p.cond);
  return p;
}

// The reduced model for x_C = S_R x_R + S_U u, s = [S_R S_U].
LinearModel Assemble(const LinearModel& model, const Partition& p, const Eigen::MatrixXd& s) {
  const auto r = static_cast<Eigen::Index>(p.keep.size());
  const Eigen::Index m = model.NumInputs();
  LinearModel out;
  out.A = p.a_rr;
  out.B = p.b_r;
  out.C = p.c_r;
  out.D = model.D;
  if (!p.cond.empty()) {
    out.A += p.a_rc * s.leftCols(r);
    out.B += p.a_rc * s.rightCols(m);
    out.C += p.c_c * s.leftCols(r);
    out.D += p.c_c * s.rightCols(m);
  }
  if (!model.states.empty()) {
    for (int k : p.keep) out.states.push_back(model.states[static_cast<std::size_t>(k)]);
  }
  out.inputs = model.inputs;
  out.outputs = model.outputs;
  return out;
}

Eigen::MatrixXd Forcing(const Partition& p) {
  Eigen::MatrixXd rhs(p.a_cr.rows(), p.a_cr.cols() + p.b_c.cols());
  rhs << p.a_cr, p.b_c;
  return rhs;
}

// Spectral projector of `a` onto its eigenvalues with |lambda| > radius. The Cayley transform
// Z = (a/r - I)^-1 (a/r + I) maps |lambda| < r to Re z < 0 and |lambda| > r to Re z > 0, so
// (I + sign(Z)) / 2 is the projector; sign(Z) by Newton's iteration with determinant scaling
// (Higham, Functions of Matrices, Alg. 5.14), which needs no eigenvectors.
Eigen::MatrixXd FastProjector(const Eigen::MatrixXd& a, double radius) {
  const Eigen::Index n = a.rows();
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd m = a / radius;
  const Eigen::PartialPivLU<Eigen::MatrixXd> shifted(m - identity);
  Eigen::MatrixXd x = shifted.solve(m + identity);
  auto on_circle = [&] {
    return std::invalid_argument(fmt::format(
        "Cannot separate slow from fast modes: an eigenvalue of the condensed block lies on or "
        "next to the split circle |lambda| = {:.4g} 1/s.",
        radius));
  };
  if (!x.allFinite()) throw on_circle();
  bool converged = false;
  for (int it = 0; it < 100 && !converged; ++it) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(x);
    const double det = std::abs(lu.determinant());
    const double mu =
        det > 0 && std::isfinite(det) ? std::pow(det, -1.0 / static_cast<double>(n)) : 1.0;
    const Eigen::MatrixXd next = 0.5 * (mu * x + lu.inverse() / mu);
    if (!next.allFinite()) throw on_circle();
    const double change = (next - x).lpNorm<1>();
    converged = change <= 1e-13 * static_cast<double>(n) * next.lpNorm<1>();
    x = next;
  }
  const Eigen::MatrixXd p = 0.5 * (identity + x);
  // A projector whose square is not itself: the iteration did not settle (an eigenvalue is too
  // close to the circle for the split to mean anything).
  if (!converged || (p * p - p).lpNorm<1>() > 1e-8 * std::max(1.0, p.lpNorm<1>()))
    throw on_circle();
  return p;
}

}  // namespace

LinearModel Condense(const LinearModel& model, const std::vector<int>& keep_indices) {
  const Partition p = Split(model, keep_indices);
  if (p.cond.empty()) return Assemble(model, p, {});
  // Full pivoting gives a rank decision relative to the largest pivot (threshold eps * size),
  // which is what "singular" should mean for a block whose scale is arbitrary.
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(p.a_cc);
  if (!lu.isInvertible()) {
    throw std::invalid_argument(
        fmt::format("Cannot condense: the block A_CC of the condensed states [{}] is singular "
                    "(rank {} of {}), so setting "
                    "their derivatives to zero does not determine them; keep at least one state "
                    "of the singular part.",
                    fmt::join(p.cond, ", "), lu.rank(), p.cond.size()));
  }
  // x_C = S_R x_R + S_U u with S_R = -A_CC^-1 A_CR, S_U = -A_CC^-1 B_C.
  return Assemble(model, p, -lu.solve(Forcing(p)));
}

double SlowModeSplitRadius(const LinearModel& model, const std::vector<int>& keep_indices,
                           double slow_below_rad_s) {
  const Partition p = Split(model, keep_indices);
  if (p.cond.empty() || !(slow_below_rad_s > 0)) return 0.0;
  const Eigen::VectorXcd eig = p.a_cc.eigenvalues();
  double slow_max = -1.0, fast_min = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < eig.size(); ++k) {
    const double r = std::abs(eig[k]);
    if (r < slow_below_rad_s) {
      slow_max = std::max(slow_max, r);
    } else {
      fast_min = std::min(fast_min, r);
    }
  }
  if (slow_max < 0) return 0.0;
  if (!std::isfinite(fast_min)) return 2.0 * slow_below_rad_s;  // every removed mode is slow
  // A zero eigenvalue (a neutral state) has no geometric middle: split at a tenth of the gap's top.
  return slow_max > 0 ? std::sqrt(slow_max * fast_min) : 0.1 * fast_min;
}

TwoTimeScaleCondensation CondenseTwoTimeScale(const LinearModel& model,
                                              const std::vector<int>& keep_indices,
                                              double split_radius_rad_s) {
  if (!(split_radius_rad_s >= 0) || !std::isfinite(split_radius_rad_s)) {
    throw std::invalid_argument(fmt::format(
        "The split radius between slow and fast modes must be a finite number >= 0, not {}.",
        split_radius_rad_s));
  }
  const Partition p = Split(model, keep_indices);
  TwoTimeScaleCondensation out;
  const auto c = static_cast<Eigen::Index>(p.cond.size());
  std::vector<std::complex<double>> slow;
  if (c > 0 && split_radius_rad_s > 0) {
    const Eigen::VectorXcd eig = p.a_cc.eigenvalues();
    for (Eigen::Index k = 0; k < eig.size(); ++k)
      if (std::abs(eig[k]) < split_radius_rad_s) slow.push_back(eig[k]);
  }
  if (slow.empty()) {
    out.model = Condense(model, keep_indices);
    out.residualized_modes = static_cast<int>(c);
    return out;
  }
  std::sort(slow.begin(), slow.end(), [](const auto& a, const auto& b) {
    return std::abs(a) != std::abs(b) ? std::abs(a) < std::abs(b) : a.imag() > b.imag();
  });
  const Eigen::MatrixXd p_fast = FastProjector(p.a_cc, split_radius_rad_s);
  const Eigen::MatrixXd p_slow = Eigen::MatrixXd::Identity(c, c) - p_fast;
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(p.a_cc + split_radius_rad_s * p_slow);
  out.model = Assemble(model, p, -lu.solve(p_fast * Forcing(p)));
  out.split_radius_rad_s = split_radius_rad_s;
  out.slow_eigenvalues = std::move(slow);
  out.residualized_modes = static_cast<int>(c) - static_cast<int>(out.slow_eigenvalues.size());
  return out;
}

}  // namespace rotorhq
