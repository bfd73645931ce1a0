#pragma once
/// \file
/// Control inputs of the model: the swashplate and tail-rotor pitch (bare airframe) and the pilot's
/// four inceptors (closed loop, through the FCS).

namespace rotorhq {

/// Blade pitch controls, rad: theta = theta0 + twist*(r/R - 0.75) + theta1c cos(psi) + theta1s
/// sin(psi) (theta0 is the collective at 0.75 R). Positive theta1c rolls the aircraft left,
/// positive theta1s pitches it nose up, positive tail-rotor collective yaws it nose left
/// (counter-clockwise main rotor seen from above, tail-rotor thrust to starboard).
/// S is the scalar type (double, or a jet of core/model/scalar.hpp).
template <class S = double>
struct ControlsT {
  S theta0 = S(0.0);
  S theta1c = S(0.0);
  S theta1s = S(0.0);
  S theta_tr = S(0.0);
};
using Controls = ControlsT<double>;

inline constexpr int kNumControls = 4;

/// The pilot's inputs as perturbations from trim: lateral and longitudinal are attitude commands
/// (rad of commanded roll / pitch attitude, positive right roll / nose up), collective is rad of
/// collective pitch, pedal is a yaw-rate command (rad/s, positive nose right).
/// For any scalar type of core/model/scalar.hpp (jets: derivatives with respect to the pilot's
/// inputs, the closed loop's B and D matrices).
template <class S = double>
struct PilotInputsT {
  S lateral = S(0.0), longitudinal = S(0.0);  ///< attitude commands, rad
  S collective = S(0.0);                      ///< rad
  S pedal = S(0.0);                           ///< yaw-rate command, rad/s
};
using PilotInputs = PilotInputsT<double>;

/// The inputs as constants of scalar type S (no derivatives).
template <class S>
PilotInputsT<S> CastPilot(const PilotInputs& p) {
  return {S(p.lateral), S(p.longitudinal), S(p.collective), S(p.pedal)};
}

inline constexpr int kNumPilotInputs = 4;
enum PilotAxis : int { kLateral = 0, kLongitudinal, kCollective, kPedal };

}  // namespace rotorhq
