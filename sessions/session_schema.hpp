#pragma once
/// \file
/// The one description of every struct of a session document: its keys, in document order, and the
/// member each key holds. The reader, the writer, equality and the error locator (which member a
/// validator's complaint is about) all walk these descriptions (Drake's `Serialize(Archive*)`
/// pattern), so a member described once is read, written and compared; a member not described is
/// neither, which the round-trip tests (tests/sessions/session_random.hpp sets every member by
/// hand) catch.
///
/// An archive `a` offers:
///   a.Field(key, member [, limits])    a required value
///   a.Optional(key, member [, limits]) a value older files may lack (the default then); always
///                                      written, except an empty list
///   a.Object(key, member)              a nested struct with its own Describe
/// Members are doubles, ints, bools, strings, nested structs, or the document's own types (designs,
/// bounds, enums by name, ...), which each archive handles by overload. `member` is const for
/// archives that only look (the writer, equality).

#include <concepts>
#include <limits>
#include <string_view>
#include <type_traits>
#include <vector>

#include "core/design/problem.hpp"
#include "core/model/aircraft.hpp"
#include "core/optimize/settings.hpp"
#include "sessions/session.hpp"

namespace rotorhq::sessions::schema {

/// The accepted range of a number: |x| <= max_abs, and x >= min (`below_min` says why not).
struct Limits {
  double max_abs = kMaxParameterMagnitude;
  double min = -std::numeric_limits<double>::infinity();
  std::string_view below_min = {};
};
/// Model quantities (the default): |x| <= kMaxParameterMagnitude.
inline constexpr Limits kParameter{};
/// Recorded results: |x| <= kMaxResultMagnitude.
inline constexpr Limits kResult{kMaxResultMagnitude};
/// Counts: 0 .. INT_MAX.
inline constexpr Limits kCount{static_cast<double>(std::numeric_limits<int>::max()), 0.0,
                               "a count cannot be negative"};

/// An optional number the writer leaves out when it has this value (its default), so that a file
/// not using the setting reads as before in earlier releases.
struct OmitWhen {
  double value = 0.0;
};

/// S is T or const T.
template <class S, class T>
concept Is = std::same_as<std::remove_const_t<S>, T>;

template <class A, Is<RotorParameters> S>
void Describe(A& a, S& s) {
  a.Field("num_blades", s.num_blades);
  a.Field("radius_m", s.radius_m);
  a.Field("solidity", s.solidity);
  a.Field("omega_rad_s", s.omega_rad_s);
  a.Field("lift_slope_per_rad", s.lift_slope_per_rad);
  a.Field("profile_drag_coefficient", s.profile_drag_coefficient);
  a.Field("twist_rad", s.twist_rad);
  a.Field("hinge_offset_ratio", s.hinge_offset_ratio);
  a.Field("blade_inertia_kg_m2", s.blade_inertia_kg_m2);
  a.Field("root_cutout_ratio", s.root_cutout_ratio);
  a.Field("tip_loss_factor", s.tip_loss_factor);
  a.Field("precone_rad", s.precone_rad);
  a.Field("flap_structural_damping_ratio", s.flap_structural_damping_ratio);
  a.Field("lag_structural_damping_ratio", s.lag_structural_damping_ratio);
  a.Field("shaft_tilt_forward_rad", s.shaft_tilt_forward_rad);
  a.Field("gauss_points", s.gauss_points);
}

template <class A, Is<TailRotorParameters> S>
void Describe(A& a, S& s) {
  a.Field("radius_m", s.radius_m);
  a.Field("solidity", s.solidity);
  a.Field("omega_rad_s", s.omega_rad_s);
  a.Field("lift_slope_per_rad", s.lift_slope_per_rad);
  a.Field("x_m", s.x_m);
  a.Field("z_m", s.z_m);
}

template <class A, Is<FuselageParameters> S>
void Describe(A& a, S& s) {
  a.Field("gross_mass_kg", s.gross_mass_kg);
  a.Field("ixx_kg_m2", s.ixx_kg_m2);
  a.Field("iyy_kg_m2", s.iyy_kg_m2);
  a.Field("izz_kg_m2", s.izz_kg_m2);
  a.Field("ixz_kg_m2", s.ixz_kg_m2);
  a.Field("hub_height_over_radius", s.hub_height_over_radius);
  a.Field("hub_x_m", s.hub_x_m);
}

template <class A, Is<FcsParameters> S>
void Describe(A& a, S& s) {
  a.Field("roll_damping_per_s", s.roll_damping_per_s);
  a.Field("roll_control_per_s2", s.roll_control_per_s2);
  a.Field("pitch_damping_per_s", s.pitch_damping_per_s);
  a.Field("pitch_control_per_s2", s.pitch_control_per_s2);
  a.Field("yaw_damping_per_s", s.yaw_damping_per_s);
  a.Field("yaw_control_per_s2", s.yaw_control_per_s2);
  a.Field("roll_sensitivity", s.roll_sensitivity);
  a.Field("pitch_sensitivity", s.pitch_sensitivity);
  a.Field("yaw_sensitivity", s.yaw_sensitivity);
  a.Field("collective_sensitivity", s.collective_sensitivity);
  // Sessions written before the velocity compensation existed get the built-in values.
  a.Optional("roll_u_per_m_s", s.roll_u_per_m_s);
  a.Optional("roll_v_per_m_s", s.roll_v_per_m_s);
  a.Optional("pitch_u_per_m_s", s.pitch_u_per_m_s);
  a.Optional("pitch_v_per_m_s", s.pitch_v_per_m_s);
  a.Optional("roll_theta1s_per_s2", s.roll_theta1s_per_s2);
  a.Optional("pitch_theta1c_per_s2", s.pitch_theta1c_per_s2);
  a.Optional("velocity_compensation_fraction", s.velocity_compensation_fraction);
}

template <class A, Is<Environment> S>
void Describe(A& a, S& s) {
  a.Field("air_density_kg_m3", s.air_density_kg_m3);
  a.Field("gravity_m_s2", s.gravity_m_s2);
}

template <class A, Is<Aircraft> S>
void Describe(A& a, S& s) {
  a.Field("name", s.name);
  a.Field("azimuth_samples", s.azimuth_samples, Limits{1 << 20, 0, "cannot be negative"});
  a.Object("rotor", s.rotor);
  a.Object("tail_rotor", s.tail_rotor);
  a.Object("fuselage", s.fuselage);
  a.Object("fcs", s.fcs);
  a.Object("environment", s.environment);
}

template <class A, Is<ManeuverSettings> S>
void Describe(A& a, S& s) {
  a.Field("roll_amplitude_rad", s.roll_amplitude_rad);
  a.Field("pitch_amplitude_rad", s.pitch_amplitude_rad);
  a.Field("ramp_s", s.ramp_s);
  a.Field("duration_s", s.duration_s);
  a.Field("sample_rate_hz", s.sample_rate_hz);
  a.Field("relative_tolerance", s.relative_tolerance);
  // Optional: files written before the yaw and heave criteria get the defaults.
  a.Optional("yaw_rate_command_rad_s", s.yaw_rate_command_rad_s);
  a.Optional("yaw_pulse_s", s.yaw_pulse_s);
  a.Optional("collective_step_rad", s.collective_step_rad);
}

template <class A, Is<ObjectiveSettings> S>
void Describe(A& a, S& s) {
  a.Field("rate_time_constant_s", s.rate_time_constant_s);
}

template <class A, Is<ConstraintSettings> S>
void Describe(A& a, S& s) {
  a.Field("roll_quickness_chart", s.roll_quickness_chart);
  a.Field("pitch_quickness_chart", s.pitch_quickness_chart);
  a.Field("roll_bandwidth_chart", s.roll_bandwidth_chart);
  a.Field("pitch_bandwidth_chart", s.pitch_bandwidth_chart);
  // Optional: files written before the yaw criteria existed get the defaults.
  a.Optional("yaw_quickness_chart", s.yaw_quickness_chart);
  a.Optional("yaw_bandwidth_chart", s.yaw_bandwidth_chart);
  a.Field("rotor_stability_margin_per_s", s.rotor_stability_margin_per_s);
  a.Field("closed_loop_margin_per_s", s.closed_loop_margin_per_s);
  a.Optional("classes", s.classes);
  // Optional: files written before the design margin and the switched-off constraints existed.
  a.Optional("off", s.off);
  a.Optional("design_margin", s.design_margin,
             Limits{kMaxDesignMargin, 0.0, "a design margin cannot be negative"},
             OmitWhen{ConstraintSettings{}.design_margin});
  a.Optional("objective_weight", s.objective_weight,
             Limits{1e6, 0.0, "an objective weight cannot be negative"},
             OmitWhen{ConstraintSettings{}.objective_weight});
}

template <class A, Is<ProblemSettings> S>
void Describe(A& a, S& s) {
  a.Object("maneuvers", s.maneuvers);
  a.Object("objective", s.objective);
  a.Object("constraints", s.constraints);
}

template <class A, Is<OptimizerSettings> S>
void Describe(A& a, S& s) {
  a.Field("algorithm", s.algorithm);
  a.Field("roll_quickness_gradient", s.roll_quickness_gradient);
  a.Field("pitch_quickness_gradient", s.pitch_quickness_gradient);
  // Optional: files written before these settings existed get the defaults.
  a.Optional("fit_weighting", s.fit_weighting);
  a.Optional("effort_gradient", s.effort_gradient);
  a.Field("max_iterations", s.max_iterations);
  a.Field("use_move_limits", s.use_move_limits);
  a.Field("move_limit_fraction", s.move_limit_fraction);
  a.Field("relative_step", s.relative_step);
  a.Field("step_floor_fraction", s.step_floor_fraction);
  a.Field("tolerance", s.tolerance);
  a.Field("frozen", s.frozen);  // the names of the frozen variables
}

template <class A, Is<GradientFallback> S>
void Describe(A& a, S& s) {
  a.Field("constraint", s.constraint);
  a.Field("method", s.method);
  a.Field("reason", s.reason);
}

template <class A, Is<IterationRecord> S>
void Describe(A& a, S& s) {
  a.Field("k", s.k, kCount);
  a.Field("kind", s.kind);
  a.Field("accepted", s.accepted);
  a.Field("design", s.design);  // may lie outside today's bounds, but usable by the model
  a.Field("objective", s.objective, kResult);
  a.Field("control_effort_deg2_s", s.control_effort, kResult);
  a.Field("max_violation", s.max_violation, kResult);
  a.Field("feasible", s.feasible);
  a.Field("phase", s.phase);
  a.Field("constraints", s.constraints);  // {id: g, ...} in evaluation order
  a.Field("gradient_method", s.gradient_method);
  a.Field("function_evaluations", s.function_evaluations, kCount);
  a.Field("gradient_evaluations", s.gradient_evaluations, kCount);
  a.Field("wall_time_s", s.wall_time_s,
          Limits{kMaxResultMagnitude, 0.0, "a wall time cannot be negative"});
  a.Field("note", s.note);
  a.Optional("fallbacks", s.fallbacks);  // written only when not empty
}

template <class A, Is<SessionState> S>
void Describe(A& a, S& s) {
  a.Field("design", s.design);
  a.Object("optimizer", s.optimizer);
  a.Field("view", s.view);
  // Optional: state lines written before the workbench edited the problem lack it.
  a.Optional("problem", s.problem);
}

/// The session below "format" and "version" (which the reader checks first and the writer writes
/// first).
template <class A, Is<Session> S>
void Describe(A& a, S& s) {
  a.Field("name", s.name);
  a.Object("aircraft", s.aircraft);
  a.Field("design", s.design);
  a.Field("initial_design", s.initial_design);
  a.Field("bounds", s.bounds);
  a.Optional("links", s.links);
  a.Optional("spec_file", s.spec_file);
  a.Object("problem", s.problem);
  a.Object("optimizer", s.optimizer);
  a.Field("history", s.history);
  a.Optional("notes", s.notes);
  a.Optional("studies", s.studies);  // written only when not empty
  a.Optional("view", s.view);
}

/// Calls `f(path, member)` for every value (not nested object) of a description, in order; `path`
/// holds the keys from `s` down to the member.
template <class F>
class LeafVisitor {
 public:
  explicit LeafVisitor(F& f) : f_(f) {}
  template <class T, class... L>
  void Field(std::string_view key, T& v, L...) {
    path_.push_back(key);
    f_(path_, v);
    path_.pop_back();
  }
  template <class T, class... L>
  void Optional(std::string_view key, T& v, L...) {
    Field(key, v);
  }
  template <class S>
  void Object(std::string_view key, S& s) {
    path_.push_back(key);
    Describe(*this, s);
    path_.pop_back();
  }

 private:
  F& f_;
  std::vector<std::string_view> path_;
};

template <class S, class F>
void ForEachLeaf(S& s, F&& f) {
  LeafVisitor<std::remove_reference_t<F>> visitor(f);
  Describe(visitor, s);
}

}  // namespace rotorhq::sessions::schema
