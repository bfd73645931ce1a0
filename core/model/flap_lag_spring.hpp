#pragma once
/// \file
/// Ormiston-Hodges flap-lag structural coupling of the blade root springs (Ref. 17 of the paper).

#include <Eigen/Dense>

#include "core/model/scalar.hpp"

namespace rotorhq {

/// Root-spring stiffness matrix, N·m/rad, acting on (beta, zeta) with beta positive up and zeta
/// positive lagging (against the rotation). The flexibility is split between springs in the hub,
/// which do not rotate with pitch, and springs in the blade, which rotate with the root pitch
/// `theta_root_rad`: compliance C = (1-R) diag(1/k_beta, 1/k_zeta) + R P diag(1/k_beta, 1/k_zeta)
/// P, with P = [[cos, sin], [sin, -cos]](theta) the rotation to the blade's principal axes for a
/// lag-positive-aft coordinate (so the off-diagonal term is K_beta_zeta = -R (k_zeta - k_beta)
/// sin(theta) cos(theta) / Delta, the negative of helicopter-model.md's form, which takes lag
/// positive forward). R = 0: no coupling; R = 1, theta = 90 deg: flap and lag stiffness swap.
/// Preconditions: k > 0, 0<=R<=1.
Eigen::Matrix2d FlapLagStiffness(double k_beta, double k_zeta, double coupling_r,
                                 double theta_root_rad);
/// The same for any scalar type of core/model/scalar.hpp (instantiated for double and the jets).
template <class S>
Eigen::Matrix<S, 2, 2> FlapLagStiffnessT(const S& k_beta, const S& k_zeta, const S& coupling_r,
                                         const S& theta_root_rad);

}  // namespace rotorhq
