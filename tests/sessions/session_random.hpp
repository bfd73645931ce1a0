#pragma once
// Random sessions for the round-trip property tests. Every field of the session is set by its own
// named mutator, written out here field by field (independently of sessions/session_schema.hpp), so
// that a test can check that each one reaches the file and comes back.

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "sessions/session.hpp"

namespace rotorhq::sessions::testing {

using Rng = std::mt19937_64;

inline double Uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
inline int UniformInt(Rng& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}
inline bool Coin(Rng& rng, double p = 0.5) { return Uniform(rng, 0.0, 1.0) < p; }

// A value near `v` with a full 53-bit mantissa (not a short decimal), so exactness is really
// tested.
inline double Near(Rng& rng, double v, double rel = 0.05) {
  return v * (1.0 + Uniform(rng, -rel, rel));
}

// Doubles that are hard to print and read back: sub-normals, negative zero, thirds, extremes.
inline double Awkward(Rng& rng, double max_abs) {
  const double picks[] = {0.0,
                          -0.0,
                          std::numeric_limits<double>::denorm_min(),
                          -std::numeric_limits<double>::min(),
                          1.0 / 3.0,
                          0.1 + 0.2,
                          max_abs,
                          -max_abs,
                          std::nextafter(1.0, 2.0),
                          123456789.123456789,
                          Uniform(rng, -max_abs, max_abs) * 1e-3};
  return picks[std::uniform_int_distribution<std::size_t>(0, std::size(picks) - 1)(rng)];
}

// Text with ASCII, JSON specials, control characters, combining marks, CJK, emoji and sometimes a
// NUL.
inline std::string RandomText(Rng& rng, int max_pieces = 8) {
  static const std::vector<std::string> pieces = {
      "notes",       " ",           "\"quoted\"", "back\\slash",
      "line\nbreak", "tab\t",       "\x01\x1f",   "k_β",
      "ζ",           "φ̇",           "日本語",     "🚁",
      "é",           "\u00ad",      "\u2028",     "{[,:]}",
      "/ ~0 ~1",     "Ω = 424 rpm", "",           std::string("nul\0byte", 8)};
  std::string s;
  const int n = UniformInt(rng, 0, max_pieces);
  for (int i = 0; i < n; ++i)
    s += pieces[std::uniform_int_distribution<std::size_t>(0, pieces.size() - 1)(rng)];
  return s;
}

inline nlohmann::json RandomJson(Rng& rng, int depth) {
  const int kind = UniformInt(rng, 0, depth > 0 ? 8 : 6);
  switch (kind) {
    case 0:
      return nullptr;
    case 1:
      return Coin(rng);
    case 2:
      return static_cast<std::int64_t>(std::uniform_int_distribution<std::int64_t>()(rng));
    case 3:
      return std::numeric_limits<std::uint64_t>::max() -
             static_cast<std::uint64_t>(UniformInt(rng, 0, 9));
    case 4:
      return Awkward(rng, 1e300);
    case 5:
      return Uniform(rng, -1e6, 1e6);
    case 6:
      return RandomText(rng, 3);
    case 7: {
      nlohmann::json a = nlohmann::json::array();
      for (int i = UniformInt(rng, 0, 4); i > 0; --i) a.push_back(RandomJson(rng, depth - 1));
      return a;
    }
    default: {
      nlohmann::json o = nlohmann::json::object();
      for (int i = UniformInt(rng, 0, 4); i > 0; --i)
        o[RandomText(rng, 2) + std::to_string(i)] = RandomJson(rng, depth - 1);
      return o;
    }
  }
}

// A physically usable design within `b`.
inline Design RandomDesignWithin(Rng& rng, const DesignBounds& b) {
  Design d;
  for (int i = 0; i < kNumDesignVariables; ++i) {
    const auto k = static_cast<std::size_t>(i);
    d[i] = b.lower[k] + Uniform(rng, 0.0, 1.0) * (b.upper[k] - b.lower[k]);
  }
  return d;
}

inline IterationRecord RandomRecord(Rng& rng, int k) {
  IterationRecord r;
  r.k = k;
  r.kind = std::vector<std::string>{"iteration", "rejected",
                                    "evaluation"}[static_cast<std::size_t>(UniformInt(rng, 0, 2))];
  r.accepted = Coin(rng);
  r.design = RandomDesignWithin(rng, DesignBounds::Default());
  r.objective = Coin(rng) ? Awkward(rng, kMaxResultMagnitude) : Uniform(rng, 0.0, 5e4);
  r.control_effort = Uniform(rng, 0.0, 5e4);
  r.max_violation = Coin(rng) ? 0.0 : Uniform(rng, 0.0, 3.0);
  r.feasible = Coin(rng);
  r.phase = Coin(rng) ? "feasibility" : "effort";
  if (Coin(rng, 0.8)) {
    for (std::string_view id : ConstraintNames()) {
      r.constraints.push_back(
          {std::string(id), Coin(rng, 0.1) ? Awkward(rng, 1e30) : Uniform(rng, -2, 2)});
    }
  }
  r.gradient_method = Coin(rng) ? "tf3" : RandomText(rng, 2);
  r.function_evaluations = UniformInt(rng, 0, 100000);
  r.gradient_evaluations = UniformInt(rng, 0, 100000);
  r.wall_time_s = Uniform(rng, 0.0, 1e5);
  r.note = RandomText(rng, 3);
  if (Coin(rng, 0.3)) {
    for (int i = UniformInt(rng, 1, 2); i > 0; --i)
      r.fallbacks.push_back({Coin(rng) ? "roll quickness" : RandomText(rng, 2),
                             Coin(rng) ? "ss4" : RandomText(rng, 1), RandomText(rng, 4)});
  }
  return r;
}

struct Mutator {
  std::string field;
  std::function<void(Session&, Rng&)> apply;
};

// One mutator per field of the session (the aircraft's num_blades is not among them:
// ValidateAircraft admits only 4). Applying all of them to a preset gives a random session that
// passes every validator.
inline const std::vector<Mutator>& Mutators() {
  static const std::vector<Mutator> m = [] {
    std::vector<Mutator> v;
    auto add = [&](std::string name, std::function<void(Session&, Rng&)> f) {
      v.push_back({std::move(name), std::move(f)});
    };
    add("name", [](Session& s, Rng& g) { s.name = RandomText(g); });
    add("aircraft.name", [](Session& s, Rng& g) { s.aircraft.name = RandomText(g); });
    add("aircraft.azimuth_samples",
        [](Session& s, Rng& g) { s.aircraft.azimuth_samples = UniformInt(g, 4, 64); });
    // Rotor.
    add("rotor.radius_m",
        [](Session& s, Rng& g) { s.aircraft.rotor.radius_m = Near(g, 4.91, 0.5); });
    add("rotor.solidity",
        [](Session& s, Rng& g) { s.aircraft.rotor.solidity = Near(g, 0.07, 0.5); });
    add("rotor.omega_rad_s",
        [](Session& s, Rng& g) { s.aircraft.rotor.omega_rad_s = Near(g, 44.4, 0.5); });
    add("rotor.lift_slope_per_rad",
        [](Session& s, Rng& g) { s.aircraft.rotor.lift_slope_per_rad = Near(g, 6.0, 0.1); });
    add("rotor.profile_drag_coefficient",
        [](Session& s, Rng& g) { s.aircraft.rotor.profile_drag_coefficient = Near(g, 0.01, 0.9); });
    add("rotor.twist_rad",
        [](Session& s, Rng& g) { s.aircraft.rotor.twist_rad = Near(g, -0.14, 0.9); });
    add("rotor.hinge_offset_ratio",
        [](Session& s, Rng& g) { s.aircraft.rotor.hinge_offset_ratio = Near(g, 0.0107, 0.9); });
    add("rotor.blade_inertia_kg_m2",
        [](Session& s, Rng& g) { s.aircraft.rotor.blade_inertia_kg_m2 = Near(g, 118.34, 0.5); });
    add("rotor.root_cutout_ratio",
        [](Session& s, Rng& g) { s.aircraft.rotor.root_cutout_ratio = Near(g, 0.12, 0.5); });
    add("rotor.tip_loss_factor",
        [](Session& s, Rng& g) { s.aircraft.rotor.tip_loss_factor = Uniform(g, 0.81, 1.0); });
    add("rotor.precone_rad",
        [](Session& s, Rng& g) { s.aircraft.rotor.precone_rad = Uniform(g, -0.19, 0.19); });
    add("rotor.flap_structural_damping_ratio", [](Session& s, Rng& g) {
      s.aircraft.rotor.flap_structural_damping_ratio = Uniform(g, 0.0, 0.49);
    });
    add("rotor.lag_structural_damping_ratio", [](Session& s, Rng& g) {
      s.aircraft.rotor.lag_structural_damping_ratio = Uniform(g, 0.0, 0.49);
    });
    add("rotor.shaft_tilt_forward_rad", [](Session& s, Rng& g) {
      s.aircraft.rotor.shaft_tilt_forward_rad = Uniform(g, -0.19, 0.19);
    });
    add("rotor.gauss_points",
        [](Session& s, Rng& g) { s.aircraft.rotor.gauss_points = UniformInt(g, 2, 12); });
    // Tail rotor.
    add("tail_rotor.radius_m",
        [](Session& s, Rng& g) { s.aircraft.tail_rotor.radius_m = Near(g, 0.95, 0.5); });
    add("tail_rotor.solidity",
        [](Session& s, Rng& g) { s.aircraft.tail_rotor.solidity = Near(g, 0.12, 0.5); });
    add("tail_rotor.omega_rad_s",
        [](Session& s, Rng& g) { s.aircraft.tail_rotor.omega_rad_s = Near(g, 232.5, 0.5); });
    add("tail_rotor.lift_slope_per_rad",
        [](Session& s, Rng& g) { s.aircraft.tail_rotor.lift_slope_per_rad = Near(g, 5.7, 0.1); });
    add("tail_rotor.x_m",
        [](Session& s, Rng& g) { s.aircraft.tail_rotor.x_m = Near(g, -6.0, 0.5); });
    add("tail_rotor.z_m",
        [](Session& s, Rng& g) { s.aircraft.tail_rotor.z_m = Near(g, -1.72, 2.0); });
    // Fuselage.
    add("fuselage.gross_mass_kg",
        [](Session& s, Rng& g) { s.aircraft.fuselage.gross_mass_kg = Near(g, 2202.19, 0.5); });
    add("fuselage.ixx_kg_m2",
        [](Session& s, Rng& g) { s.aircraft.fuselage.ixx_kg_m2 = Near(g, 1433.0, 0.2); });
    add("fuselage.iyy_kg_m2",
        [](Session& s, Rng& g) { s.aircraft.fuselage.iyy_kg_m2 = Near(g, 4973.0, 0.5); });
    add("fuselage.izz_kg_m2",
        [](Session& s, Rng& g) { s.aircraft.fuselage.izz_kg_m2 = Near(g, 4099.0, 0.2); });
    add("fuselage.ixz_kg_m2",
        [](Session& s, Rng& g) { s.aircraft.fuselage.ixz_kg_m2 = Near(g, 660.0, 0.5); });
    add("fuselage.hub_height_over_radius", [](Session& s, Rng& g) {
      s.aircraft.fuselage.hub_height_over_radius = Uniform(g, 0.01, 0.99);
    });
    add("fuselage.hub_x_m",
        [](Session& s, Rng& g) { s.aircraft.fuselage.hub_x_m = Uniform(g, -1.0, 1.0); });
    // FCS.
    add("fcs.roll_damping_per_s",
        [](Session& s, Rng& g) { s.aircraft.fcs.roll_damping_per_s = Near(g, -8.661, 0.5); });
    add("fcs.roll_control_per_s2",
        [](Session& s, Rng& g) { s.aircraft.fcs.roll_control_per_s2 = Near(g, -121.87, 0.5); });
    add("fcs.pitch_damping_per_s",
        [](Session& s, Rng& g) { s.aircraft.fcs.pitch_damping_per_s = Near(g, -2.015, 0.5); });
    add("fcs.pitch_control_per_s2",
        [](Session& s, Rng& g) { s.aircraft.fcs.pitch_control_per_s2 = Near(g, 27.8, 0.5); });
    add("fcs.yaw_damping_per_s",
        [](Session& s, Rng& g) { s.aircraft.fcs.yaw_damping_per_s = Near(g, -0.389, 0.5); });
    add("fcs.yaw_control_per_s2",
        [](Session& s, Rng& g) { s.aircraft.fcs.yaw_control_per_s2 = Near(g, -15.195, 0.5); });
    add("fcs.roll_sensitivity",
        [](Session& s, Rng& g) { s.aircraft.fcs.roll_sensitivity = Near(g, 1.0, 0.5); });
    add("fcs.pitch_sensitivity",
        [](Session& s, Rng& g) { s.aircraft.fcs.pitch_sensitivity = Near(g, 1.0, 0.5); });
    add("fcs.yaw_sensitivity",
        [](Session& s, Rng& g) { s.aircraft.fcs.yaw_sensitivity = Near(g, 1.0, 0.5); });
    add("fcs.collective_sensitivity",
        [](Session& s, Rng& g) { s.aircraft.fcs.collective_sensitivity = Near(g, 1.0, 0.5); });
    add("fcs.roll_u_per_m_s",
        [](Session& s, Rng& g) { s.aircraft.fcs.roll_u_per_m_s = Near(g, 0.05, 0.5); });
    add("fcs.roll_v_per_m_s",
        [](Session& s, Rng& g) { s.aircraft.fcs.roll_v_per_m_s = Near(g, -0.1, 0.5); });
    add("fcs.pitch_u_per_m_s",
        [](Session& s, Rng& g) { s.aircraft.fcs.pitch_u_per_m_s = Near(g, 0.03, 0.5); });
    add("fcs.pitch_v_per_m_s",
        [](Session& s, Rng& g) { s.aircraft.fcs.pitch_v_per_m_s = Near(g, 0.01, 0.5); });
    add("fcs.roll_theta1s_per_s2",
        [](Session& s, Rng& g) { s.aircraft.fcs.roll_theta1s_per_s2 = Near(g, -49.44, 0.5); });
    add("fcs.pitch_theta1c_per_s2",
        [](Session& s, Rng& g) { s.aircraft.fcs.pitch_theta1c_per_s2 = Near(g, -13.25, 0.5); });
    add("fcs.velocity_compensation_fraction", [](Session& s, Rng& g) {
      s.aircraft.fcs.velocity_compensation_fraction = Near(g, 0.8, 0.2);
    });
    // Environment.
    add("environment.air_density_kg_m3",
        [](Session& s, Rng& g) { s.aircraft.environment.air_density_kg_m3 = Near(g, 1.225, 0.3); });
    add("environment.gravity_m_s2",
        [](Session& s, Rng& g) { s.aircraft.environment.gravity_m_s2 = Near(g, 9.80665, 0.3); });
    // Design, bounds, links. The bounds are narrowed at random and the current design drawn inside
    // them.
    add("bounds+design", [](Session& s, Rng& g) {
      const DesignBounds t = DesignBounds::Default();
      for (std::size_t k = 0; k < static_cast<std::size_t>(kNumDesignVariables); ++k) {
        const double span = t.upper[k] - t.lower[k];
        s.bounds.lower[k] = t.lower[k] + Uniform(g, 0.0, 0.3) * span;
        s.bounds.upper[k] = t.upper[k] - Uniform(g, 0.0, 0.3) * span;
      }
      s.design = RandomDesignWithin(g, s.bounds);
    });
    add("design", [](Session& s, Rng& g) { s.design = RandomDesignWithin(g, s.bounds); });
    add("initial_design", [](Session& s, Rng& g) {
      s.initial_design = RandomDesignWithin(g, DesignBounds::Default());
    });
    add("links", [](Session& s, Rng& g) {
      for (auto& l : s.links) l = Coin(g) ? RandomText(g, 2) : l;
    });
    add("spec_file", [](Session& s, Rng& g) {
      std::string dir = RandomText(g, 2);
      std::erase(dir, '\0');  // a path cannot hold a NUL
      s.spec_file =
          Coin(g) ? std::optional<std::string>("specs/" + dir + "my spec.json") : std::nullopt;
      if (!s.spec_file) {  // user chart ids need the user's spec
        s.problem.constraints.roll_quickness_chart = ConstraintSettings{}.roll_quickness_chart;
        s.problem.constraints.pitch_quickness_chart = ConstraintSettings{}.pitch_quickness_chart;
      }
    });
    // Problem settings. Chart ids are drawn from those of the built-in spec unless a custom spec is
    // named.
    add("maneuvers.roll_amplitude_rad", [](Session& s, Rng& g) {
      s.problem.maneuvers.roll_amplitude_rad = (Coin(g) ? 1 : -1) * Uniform(g, 0.01, 1.0);
    });
    add("maneuvers.pitch_amplitude_rad", [](Session& s, Rng& g) {
      s.problem.maneuvers.pitch_amplitude_rad = (Coin(g) ? 1 : -1) * Uniform(g, 0.01, 0.7);
    });
    add("maneuvers.ramp_s",
        [](Session& s, Rng& g) { s.problem.maneuvers.ramp_s = Uniform(g, 0.0, 1.9); });
    add("maneuvers.duration_s",
        [](Session& s, Rng& g) { s.problem.maneuvers.duration_s = Uniform(g, 1.0, 30.0); });
    add("maneuvers.sample_rate_hz",
        [](Session& s, Rng& g) { s.problem.maneuvers.sample_rate_hz = Uniform(g, 20.0, 2000.0); });
    add("maneuvers.relative_tolerance", [](Session& s, Rng& g) {
      s.problem.maneuvers.relative_tolerance = std::pow(10.0, Uniform(g, -12.0, -4.0));
    });
    add("maneuvers.yaw_rate_command_rad_s", [](Session& s, Rng& g) {
      s.problem.maneuvers.yaw_rate_command_rad_s = (Coin(g) ? 1 : -1) * Uniform(g, 0.01, 3.0);
    });
    add("maneuvers.yaw_pulse_s",
        [](Session& s, Rng& g) { s.problem.maneuvers.yaw_pulse_s = Uniform(g, 0.05, 0.95); });
    add("maneuvers.collective_step_rad", [](Session& s, Rng& g) {
      s.problem.maneuvers.collective_step_rad = (Coin(g) ? 1 : -1) * Uniform(g, 1e-4, 0.08);
    });
    add("objective.rate_time_constant_s", [](Session& s, Rng& g) {
      s.problem.objective.rate_time_constant_s = Uniform(g, 0.0, 10.0);
    });
    add("constraints.charts", [](Session& s, Rng& g) {
      auto& c = s.problem.constraints;
      if (s.spec_file) {
        c.roll_quickness_chart = "user-roll-" + RandomText(g, 1);
        c.pitch_quickness_chart = "user-pitch-" + RandomText(g, 1);
      }
      c.roll_bandwidth_chart = Coin(g) ? "roll-bandwidth-tat" : "roll-bandwidth-other";
      c.pitch_bandwidth_chart = Coin(g) ? "pitch-bandwidth-tat" : "pitch-bandwidth-other";
      c.yaw_bandwidth_chart = Coin(g) ? "yaw-bandwidth-tat" : "yaw-bandwidth-other";
      c.yaw_quickness_chart = Coin(g) ? "yaw-quickness-tat" : "yaw-quickness-other";
    });
    add("constraints.classes", [](Session& s, Rng& g) {
      auto& classes = s.problem.constraints.classes;
      classes.clear();
      for (std::string_view id : StandardConstraintNames()) {
        if (Coin(g) && Coin(g)) classes[std::string(id)] = kConstraintClasses[UniformInt(g, 0, 3)];
      }
    });
    add("constraints.off", [](Session& s, Rng& g) {
      auto& off = s.problem.constraints.off;
      off.clear();
      for (std::string_view id : StandardConstraintNames()) {
        if (Coin(g) && Coin(g) && Coin(g)) off.insert(std::string(id));
      }
    });
    add("constraints.design_margin", [](Session& s, Rng& g) {
      s.problem.constraints.design_margin = Uniform(g, 0.0, kMaxDesignMargin);
    });
    add("constraints.objective_weight",
        [](Session& s, Rng& g) { s.problem.constraints.objective_weight = Uniform(g, 1e-3, 1e3); });
    add("constraints.rotor_stability_margin_per_s", [](Session& s, Rng& g) {
      s.problem.constraints.rotor_stability_margin_per_s = Uniform(g, -10.0, 10.0);
    });
    add("constraints.closed_loop_margin_per_s", [](Session& s, Rng& g) {
      s.problem.constraints.closed_loop_margin_per_s = Uniform(g, -10.0, 10.0);
    });
    // Optimizer settings.
    add("optimizer.algorithm", [](Session& s, Rng& g) {
      s.optimizer.algorithm = static_cast<Algorithm>(UniformInt(g, 0, 2));
    });
    add("optimizer.roll_quickness_gradient", [](Session& s, Rng& g) {
      s.optimizer.roll_quickness_gradient =
          static_cast<GradientMethod>(UniformInt(g, 0, kNumGradientMethods - 1));
    });
    add("optimizer.pitch_quickness_gradient", [](Session& s, Rng& g) {
      s.optimizer.pitch_quickness_gradient =
          static_cast<GradientMethod>(UniformInt(g, 0, kNumGradientMethods - 1));
    });
    add("optimizer.fit_weighting", [](Session& s, Rng& g) {
      s.optimizer.fit_weighting =
          Coin(g) ? FitWeighting::kPerPoint : FitWeighting::kFrequencyIntegral;
    });
    add("optimizer.effort_gradient", [](Session& s, Rng& g) {
      s.optimizer.effort_gradient =
          Coin(g) ? EffortGradient::kNonlinear : EffortGradient::kLinearized;
    });
    add("optimizer.max_iterations",
        [](Session& s, Rng& g) { s.optimizer.max_iterations = UniformInt(g, 0, 10000); });
    add("optimizer.use_move_limits",
        [](Session& s, Rng& g) { s.optimizer.use_move_limits = Coin(g); });
    add("optimizer.move_limit_fraction",
        [](Session& s, Rng& g) { s.optimizer.move_limit_fraction = Uniform(g, 0.01, 10.0); });
    add("optimizer.relative_step", [](Session& s, Rng& g) {
      s.optimizer.relative_step = std::pow(10.0, Uniform(g, -7.9, -1.0));
    });
    add("optimizer.step_floor_fraction", [](Session& s, Rng& g) {
      s.optimizer.step_floor_fraction = std::pow(10.0, Uniform(g, -6.0, -1.0));
    });
    add("optimizer.tolerance",
        [](Session& s, Rng& g) { s.optimizer.tolerance = Uniform(g, 1e-8, 0.99); });
    add("optimizer.frozen", [](Session& s, Rng& g) {
      for (auto& f : s.optimizer.frozen) f = Coin(g, 0.3);
    });
    // History, notes, view.
    add("history", [](Session& s, Rng& g) {
      s.history.clear();
      for (int k = UniformInt(g, 0, 25); k > 0; --k)
        s.history.push_back(RandomRecord(g, static_cast<int>(s.history.size())));
    });
    add("notes", [](Session& s, Rng& g) { s.notes = RandomText(g, 20); });
    add("view", [](Session& s, Rng& g) {
      s.view = nlohmann::json::object();
      for (int i = UniformInt(g, 0, 6); i > 0; --i)
        s.view["panel" + std::to_string(i)] = RandomJson(g, 4);
    });
    return v;
  }();
  return m;
}

// A random session that passes every validator.
inline Session RandomSession(Rng& rng) {
  Session s = MakePreset(Coin(rng) ? "bo105-hover" : "paper-table2-initial");
  for (const Mutator& m : Mutators()) m.apply(s, rng);
  return s;
}

}  // namespace rotorhq::sessions::testing
