#include "core/model/flap_lag_spring.hpp"

#include <cassert>
#include <cmath>

namespace rotorhq {

template <class S>
Eigen::Matrix<S, 2, 2> FlapLagStiffnessT(const S& k_beta, const S& k_zeta, const S& coupling_r,
                                         const S& theta_root_rad) {
  using std::cos;
  using std::sin;
  assert(ValueOf(k_beta) > 0.0 && ValueOf(k_zeta) > 0.0);
  const S c = cos(theta_root_rad);
  const S s = sin(theta_root_rad);
  Eigen::Matrix<S, 2, 2> p;
  p << c, s, s, -c;
  Eigen::Matrix<S, 2, 2> soft = Eigen::Matrix<S, 2, 2>::Zero();
  soft(0, 0) = S(1.0 / k_beta);
  soft(1, 1) = S(1.0 / k_zeta);
  // As the double model always wrote it: Eigen folds the scalar into the product, which rounds
  // differently from scaling the evaluated product.
  const Eigen::Matrix<S, 2, 2> compliance = S(1.0 - coupling_r) * soft + coupling_r * (p * soft * p);
  return compliance.inverse();
}

Eigen::Matrix2d FlapLagStiffness(double k_beta, double k_zeta, double coupling_r,
                                 double theta_root_rad) {
  return FlapLagStiffnessT<double>(k_beta, k_zeta, coupling_r, theta_root_rad);
}

template Eigen::Matrix<double, 2, 2> FlapLagStiffnessT(const double&, const double&,
                                                       const double&, const double&);
template Eigen::Matrix<DesignJet, 2, 2> FlapLagStiffnessT(const DesignJet&, const DesignJet&,
                                                          const DesignJet&, const DesignJet&);
template Eigen::Matrix<HalfJet, 2, 2> FlapLagStiffnessT(const HalfJet&, const HalfJet&,
                                                        const HalfJet&, const HalfJet&);
template Eigen::Matrix<WideJet, 2, 2> FlapLagStiffnessT(const WideJet&, const WideJet&,
                                                        const WideJet&, const WideJet&);
template Eigen::Matrix<TangentJet, 2, 2> FlapLagStiffnessT(const TangentJet&, const TangentJet&,
                                                           const TangentJet&, const TangentJet&);

}  // namespace rotorhq
