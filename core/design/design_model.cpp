#include "core/design/design_model.hpp"

namespace rotorhq {

namespace {

// The model's parameters from one value per design variable, `value(X_i)`; linked variables are
// copied under both names (the order of DesignParametersT's fields).
template <class S, class Value>
DesignParametersT<S> MapDesign(const Value& value) {
  return {value(kGainRoll),  value(kGainRoll),       value(kGainPitchRate), value(kGainPitchAttitude),
          value(kGainYaw),   value(kGainYaw),        value(kRollPole),      value(kRollPole),
          value(kPitchPole), value(kPitchPole),      value(kYawPole),       value(kFlapStiffness),
          value(kLagStiffness), value(kCoupling)};
}

}  // namespace

DesignParameters ToDesignParameters(const Design& design) {
  return MapDesign<double>([&design](int variable) { return design[variable]; });
}

DesignParametersT<DesignJet> SeededDesignParameters(const Design& design) {
  static_assert(kDesignDirections == kNumDesignVariables, "one jet direction per design variable");
  return MapDesign<DesignJet>([&design](int variable) {
    return DesignJet(design[variable], kDesignDirections, variable);
  });
}

ModelParameters BuildModelParameters(const Aircraft& aircraft, const Design& design) {
  ValidateAircraft(aircraft);
  ValidateDesignPhysics(design);
  return BuildModelParameters(aircraft, ToDesignParameters(design));
}

}  // namespace rotorhq
