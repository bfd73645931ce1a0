#include "core/design/design_model.hpp"

namespace rotorhq {

DesignParameters ToDesignParameters(const Design& design) {
  DesignParameters p;
  p.k_p = design.k_p();
  p.k_phi = design.k_phi();
  p.k_q = design.k_q();
  p.k_theta = design.k_theta();
  p.k_r = design.k_r();
  p.k_psi = design.k_psi();
  p.a1 = design.a1();
  p.a2 = design.a1();
  p.a3 = design.a3();
  p.a4 = design.a3();
  p.a_r = design.a_r();
  p.k_beta = design.k_beta();
  p.k_zeta = design.k_zeta();
  p.coupling_r = design.coupling_r();
  return p;
}

DesignParametersT<DesignJet> SeededDesignParameters(const Design& design) {
  static_assert(kDesignDirections == kNumDesignVariables, "one jet direction per design variable");
  auto seed = [&design](int variable) {
    return DesignJet(design[variable], kDesignDirections, variable);
  };
  DesignParametersT<DesignJet> p;
  p.k_p = seed(kGainRoll);
  p.k_phi = seed(kGainRoll);
  p.k_q = seed(kGainPitchRate);
  p.k_theta = seed(kGainPitchAttitude);
  p.k_r = seed(kGainYaw);
  p.k_psi = seed(kGainYaw);
  p.a1 = seed(kRollPole);
  p.a2 = seed(kRollPole);
  p.a3 = seed(kPitchPole);
  p.a4 = seed(kPitchPole);
  p.a_r = seed(kYawPole);
  p.k_beta = seed(kFlapStiffness);
  p.k_zeta = seed(kLagStiffness);
  p.coupling_r = seed(kCoupling);
  return p;
}

ModelParameters BuildModelParameters(const Aircraft& aircraft, const Design& design) {
  ValidateAircraft(aircraft);
  ValidateDesignPhysics(design);
  return BuildModelParameters(aircraft, ToDesignParameters(design));
}

}  // namespace rotorhq
