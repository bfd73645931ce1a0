#pragma once
/// \file
/// The response type of an attitude axis, checked on a linear closed loop. ADS-33 defines attitude
/// command / attitude hold (ACAH) as a steady attitude proportional to the controller input.
/// rotorhq's criterion: after a step of the pilot's attitude command, from the time the attitude
/// first reaches 90 % of the commanded attitude (where the command model's attitude phi_m settles),
/// it stays within 10 % of it for 6 s. (The model has no fuselage drag, so a held bank accelerates
/// the aircraft sideways without bound; longer holds leave hover and low speed, where the criterion
/// applies.)
///
/// Everything is computed from the exact solution of the linear model (matrix exponentials), with
/// the 90 % crossing and the extrema located exactly, so the hold margin is a smooth function of
/// the model and can be differenced by the optimizer.

#include <optional>
#include <string>

#include "core/analysis/linear_model.hpp"

namespace rotorhq::hq {

/// Options of CheckAttitudeHold, with documented defaults; Validate() throws std::invalid_argument.
struct AttitudeHoldOptions {
  double reach_fraction = 0.9;      ///< the attitude "reaches" the command at this fraction of it
  double tolerance_fraction = 0.1;  ///< the band: |attitude / command - 1| <= tolerance
  double hold_s = 6.0;              ///< how long the attitude must stay in the band
  double max_reach_time_s = 6.0;    ///< reaching the band later than this fails the criterion
  double dt_s = 0.01;               ///< sampling of the exact solution that brackets crossings
  void Validate() const;
};

/// Result of the attitude-hold check of one axis (attitudes as fractions of the command).
struct AttitudeHoldResult {
  bool holds = false;  ///< ACAH by the criterion
  std::optional<double>
      t_reach_s;         ///< when the attitude first reaches reach_fraction of the command
  double min_ratio = 0;  ///< lowest attitude / command after reaching the band (to its end)
  double max_ratio = 0;  ///< highest attitude / command over the hold window
  double end_ratio = 0;  ///< attitude / command at the end of the hold window
  /// The margin: max(1 - tolerance - min_ratio, max_ratio - 1 - tolerance) / tolerance; <= 0 when
  /// the attitude stays in the band (1 when it never reaches it).
  double margin = 1.0;
  std::string summary;  ///< one sentence: what was found
};

/// Checks the criterion on `model` for a unit step on `input`: `attitude` and `command` are the
/// indices of the outputs that hold the aircraft's attitude change and the command model's attitude
/// (whose final value is the commanded attitude). Preconditions (std::invalid_argument): a valid
/// model, indices in range.
AttitudeHoldResult CheckAttitudeHold(const LinearModel& model, int input, int attitude, int command,
                                     const AttitudeHoldOptions& options = {});

}  // namespace rotorhq::hq
