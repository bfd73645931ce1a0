#pragma once
/// \file
/// The model of one design: maps the design variables onto the values the model reads
/// (core/model/model_parameters.hpp), so that the model never depends on the design layer.

#include "core/design/design.hpp"
#include "core/model/aircraft.hpp"
#include "core/model/model_parameters.hpp"
#include "core/model/scalar.hpp"

namespace rotorhq {

/// The design's values as the model reads them; linked variables are copied under both names
/// (k_p = k_phi, k_r = k_psi, a1 = a2, a3 = a4).
DesignParameters ToDesignParameters(const Design& design);

/// The same values as jets along the design variables: direction i is X_i (DesignVariable), so a
/// linked pair moves together (d k_p / d X1 = d k_phi / d X1 = 1). The seeds of the exact gradients.
DesignParametersT<DesignJet> SeededDesignParameters(const Design& design);

/// Builds the derived constants of (aircraft, design). Validates the aircraft, then the design's
/// physics (ValidateDesignPhysics; throws std::invalid_argument with one sentence on bad values).
ModelParameters BuildModelParameters(const Aircraft& aircraft, const Design& design);

}  // namespace rotorhq
