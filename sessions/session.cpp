#include "sessions/session.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <climits>
#include <cmath>
#include <filesystem>
#include <functional>
#include <unordered_map>
#include <variant>

#include "sessions/spec_file.hpp"

namespace rotorhq::sessions {
namespace {

using nlohmann::json;
using OrderedJson = nlohmann::ordered_json;
using Pointer = json::json_pointer;

// ---------------------------------------------------------------------------------------------------
// Field tables: one entry per member of the plain parameter structs. Writing, reading, equality and
// locating a validator's complaint all walk the same table, so a key cannot be written but not
// read.

template <class S>
struct Field {
  std::string_view key;
  std::variant<double S::*, int S::*, bool S::*, std::string S::*> member;
};

// A field added to one of these structs must be added to its table below (and to the random
// sessions of tests/sessions/session_random.hpp). These size checks (LP64 layouts) catch almost
// every addition at compile time; a field small enough to hide in padding can slip through.
static_assert(
    sizeof(RotorParameters) == 14 * sizeof(double) + 2 * sizeof(double),
    "RotorParameters changed: update kRotorFields in sessions/session.cpp and the session tests");
static_assert(sizeof(TailRotorParameters) == 6 * sizeof(double),
              "TailRotorParameters changed: update kTailRotorFields in sessions/session.cpp and "
              "the session tests");
static_assert(sizeof(FuselageParameters) == 7 * sizeof(double),
              "FuselageParameters changed: update kFuselageFields in sessions/session.cpp and the "
              "session tests");
static_assert(
    sizeof(FcsParameters) == 18 * sizeof(double),
    "FcsParameters changed: update kFcsFields in sessions/session.cpp and the session tests");
static_assert(
    sizeof(Environment) == 2 * sizeof(double),
    "Environment changed: update kEnvironmentFields in sessions/session.cpp and the session tests");
static_assert(sizeof(Aircraft) == sizeof(std::string) + sizeof(RotorParameters) +
                                      sizeof(TailRotorParameters) + sizeof(FuselageParameters) +
                                      sizeof(FcsParameters) + sizeof(Environment) + sizeof(double),
              "Aircraft changed: update the aircraft reader and writer in sessions/session.cpp");
static_assert(sizeof(ManeuverSettings) == 6 * sizeof(double),
              "ManeuverSettings changed: update kManeuverFields in sessions/session.cpp and the "
              "session tests");
static_assert(sizeof(ObjectiveSettings) == 1 * sizeof(double),
              "ObjectiveSettings changed: update kObjectiveFields in sessions/session.cpp and the "
              "session tests");
static_assert(sizeof(ConstraintSettings) == 4 * sizeof(std::string) + 2 * sizeof(double),
              "ConstraintSettings changed: update kConstraintFields in sessions/session.cpp and "
              "the session tests");
static_assert(
    sizeof(ProblemSettings) ==
        sizeof(ManeuverSettings) + sizeof(ObjectiveSettings) + sizeof(ConstraintSettings),
    "ProblemSettings changed: update the problem reader and writer in sessions/session.cpp");
// Five enums and max_iterations; use_move_limits padded to 8; four doubles; frozen padded to 16. The
// fourth enum (fit_weighting) went into padding, so the size did not change when it was added: the
// size is a hint, the round-trip test's list of mutators (tests/sessions/session_random.hpp) the check.
static_assert(sizeof(OptimizerSettings) ==
                  6 * sizeof(int) + 2 * sizeof(int) + 4 * sizeof(double) + 16,
              "OptimizerSettings changed: update kOptimizerFields in sessions/session.cpp and the "
              "session tests");
static_assert(
    sizeof(IterationRecord) == 4 * sizeof(std::string) + sizeof(std::vector<double>) +
                                   sizeof(std::vector<GradientFallback>) + sizeof(Design) +
                                   8 * sizeof(double),
    "IterationRecord changed: update the record reader and writer in sessions/session.cpp");

const std::array<Field<RotorParameters>, 16> kRotorFields = {{
    {"num_blades", &RotorParameters::num_blades},
    {"radius_m", &RotorParameters::radius_m},
    {"solidity", &RotorParameters::solidity},
    {"omega_rad_s", &RotorParameters::omega_rad_s},
    {"lift_slope_per_rad", &RotorParameters::lift_slope_per_rad},
    {"profile_drag_coefficient", &RotorParameters::profile_drag_coefficient},
    {"twist_rad", &RotorParameters::twist_rad},
    {"hinge_offset_ratio", &RotorParameters::hinge_offset_ratio},
    {"blade_inertia_kg_m2", &RotorParameters::blade_inertia_kg_m2},
    {"root_cutout_ratio", &RotorParameters::root_cutout_ratio},
    {"tip_loss_factor", &RotorParameters::tip_loss_factor},
    {"precone_rad", &RotorParameters::precone_rad},
    {"flap_structural_damping_ratio", &RotorParameters::flap_structural_damping_ratio},
    {"lag_structural_damping_ratio", &RotorParameters::lag_structural_damping_ratio},
    {"shaft_tilt_forward_rad", &RotorParameters::shaft_tilt_forward_rad},
    {"gauss_points", &RotorParameters::gauss_points},
}};

const std::array<Field<TailRotorParameters>, 6> kTailRotorFields = {{
    {"radius_m", &TailRotorParameters::radius_m},
    {"solidity", &TailRotorParameters::solidity},
    {"omega_rad_s", &TailRotorParameters::omega_rad_s},
    {"lift_slope_per_rad", &TailRotorParameters::lift_slope_per_rad},
    {"x_m", &TailRotorParameters::x_m},
    {"z_m", &TailRotorParameters::z_m},
}};

const std::array<Field<FuselageParameters>, 7> kFuselageFields = {{
    {"gross_mass_kg", &FuselageParameters::gross_mass_kg},
    {"ixx_kg_m2", &FuselageParameters::ixx_kg_m2},
    {"iyy_kg_m2", &FuselageParameters::iyy_kg_m2},
    {"izz_kg_m2", &FuselageParameters::izz_kg_m2},
    {"ixz_kg_m2", &FuselageParameters::ixz_kg_m2},
    {"hub_height_over_radius", &FuselageParameters::hub_height_over_radius},
    {"hub_x_m", &FuselageParameters::hub_x_m},
}};

const std::array<Field<FcsParameters>, 11> kFcsFields = {{
    {"roll_damping_per_s", &FcsParameters::roll_damping_per_s},
    {"roll_control_per_s2", &FcsParameters::roll_control_per_s2},
    {"pitch_damping_per_s", &FcsParameters::pitch_damping_per_s},
    {"pitch_control_per_s2", &FcsParameters::pitch_control_per_s2},
    {"yaw_damping_per_s", &FcsParameters::yaw_damping_per_s},
    {"yaw_control_per_s2", &FcsParameters::yaw_control_per_s2},
    {"yaw_command_pole_rad_s", &FcsParameters::yaw_command_pole_rad_s},
    {"roll_sensitivity", &FcsParameters::roll_sensitivity},
    {"pitch_sensitivity", &FcsParameters::pitch_sensitivity},
    {"yaw_sensitivity", &FcsParameters::yaw_sensitivity},
    {"collective_sensitivity", &FcsParameters::collective_sensitivity},
}};

// Optional: sessions written before the velocity compensation existed get the built-in values.
const std::array<Field<FcsParameters>, 7> kFcsCompensationFields = {{
    {"roll_u_per_m_s", &FcsParameters::roll_u_per_m_s},
    {"roll_v_per_m_s", &FcsParameters::roll_v_per_m_s},
    {"pitch_u_per_m_s", &FcsParameters::pitch_u_per_m_s},
    {"pitch_v_per_m_s", &FcsParameters::pitch_v_per_m_s},
    {"roll_theta1s_per_s2", &FcsParameters::roll_theta1s_per_s2},
    {"pitch_theta1c_per_s2", &FcsParameters::pitch_theta1c_per_s2},
    {"velocity_compensation_fraction", &FcsParameters::velocity_compensation_fraction},
}};

const std::array<Field<Environment>, 2> kEnvironmentFields = {{
    {"air_density_kg_m3", &Environment::air_density_kg_m3},
    {"gravity_m_s2", &Environment::gravity_m_s2},
}};

const std::array<Field<ManeuverSettings>, 6> kManeuverFields = {{
    {"roll_amplitude_rad", &ManeuverSettings::roll_amplitude_rad},
    {"pitch_amplitude_rad", &ManeuverSettings::pitch_amplitude_rad},
    {"ramp_s", &ManeuverSettings::ramp_s},
    {"duration_s", &ManeuverSettings::duration_s},
    {"sample_rate_hz", &ManeuverSettings::sample_rate_hz},
    {"relative_tolerance", &ManeuverSettings::relative_tolerance},
}};

const std::array<Field<ObjectiveSettings>, 1> kObjectiveFields = {{
    {"rate_time_constant_s", &ObjectiveSettings::rate_time_constant_s},
}};

const std::array<Field<ConstraintSettings>, 6> kConstraintFields = {{
    {"roll_quickness_chart", &ConstraintSettings::roll_quickness_chart},
    {"pitch_quickness_chart", &ConstraintSettings::pitch_quickness_chart},
    {"roll_bandwidth_chart", &ConstraintSettings::roll_bandwidth_chart},
    {"pitch_bandwidth_chart", &ConstraintSettings::pitch_bandwidth_chart},
    {"rotor_stability_margin_per_s", &ConstraintSettings::rotor_stability_margin_per_s},
    {"closed_loop_margin_per_s", &ConstraintSettings::closed_loop_margin_per_s},
}};

// The enums and the frozen set of OptimizerSettings are read and written by hand.
const std::array<Field<OptimizerSettings>, 6> kOptimizerFields = {{
    {"max_iterations", &OptimizerSettings::max_iterations},
    {"use_move_limits", &OptimizerSettings::use_move_limits},
    {"move_limit_fraction", &OptimizerSettings::move_limit_fraction},
    {"relative_step", &OptimizerSettings::relative_step},
    {"step_floor_fraction", &OptimizerSettings::step_floor_fraction},
    {"tolerance", &OptimizerSettings::tolerance},
}};

const std::array<std::string_view, 4> kOptimizerExtraKeys = {"algorithm", "roll_quickness_gradient",
                                                             "pitch_quickness_gradient", "frozen"};
// Optional (sessions written before it existed use the default).
constexpr std::string_view kFitWeightingKey = "fit_weighting";
constexpr std::string_view kEffortGradientKey = "effort_gradient";
const std::array<std::string_view, 5> kAircraftGroups = {"rotor", "tail_rotor", "fuselage", "fcs",
                                                         "environment"};

const std::array<std::string_view, 15> kRecordKeys = {"k",
                                                      "kind",
                                                      "accepted",
                                                      "design",
                                                      "objective",
                                                      "control_effort_deg2_s",
                                                      "max_violation",
                                                      "feasible",
                                                      "phase",
                                                      "constraints",
                                                      "gradient_method",
                                                      "function_evaluations",
                                                      "gradient_evaluations",
                                                      "wall_time_s",
                                                      "note"};

const std::array<std::string_view, 10> kTopRequired = {
    "format",         "version", "name",    "aircraft",  "design",
    "initial_design", "bounds",  "problem", "optimizer", "history"};
const std::array<std::string_view, 4> kTopOptional = {"links", "spec_file", "notes", "view"};

// A record's optional list of quickness gradients that fell back to the full gradient (absent in
// files written before it existed, and written only when not empty).
constexpr std::string_view kFallbacksKey = "fallbacks";
const std::array<std::string_view, 3> kFallbackKeys = {"constraint", "method", "reason"};
constexpr std::size_t kMaxFallbacks = 100;

constexpr std::size_t kMaxConstraintValues = 1000;
constexpr std::size_t kMaxWarnings = 20;

bool SameDouble(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

template <class S, std::size_t N>
bool SameFields(const S& a, const S& b, const std::array<Field<S>, N>& fields) {
  for (const auto& f : fields) {
    const bool same = std::visit(
        [&](auto m) {
          using T = std::remove_cvref_t<decltype(a.*m)>;
          if constexpr (std::is_same_v<T, double>) {
            return SameDouble(a.*m, b.*m);
          } else {
            return a.*m == b.*m;
          }
        },
        f.member);
    if (!same) return false;
  }
  return true;
}

template <class S, std::size_t N>
OrderedJson FieldsToJson(const S& s, const std::array<Field<S>, N>& fields) {
  OrderedJson j = OrderedJson::object();
  for (const auto& f : fields) std::visit([&](auto m) { j[std::string(f.key)] = s.*m; }, f.member);
  return j;
}

template <class S, std::size_t N>
std::vector<std::string_view> KeysOf(const std::array<Field<S>, N>& fields) {
  std::vector<std::string_view> keys;
  for (const auto& f : fields) keys.push_back(f.key);
  return keys;
}

OrderedJson DesignToJson(const Design& d) {
  OrderedJson j = OrderedJson::object();
  for (int i = 0; i < kNumDesignVariables; ++i) j[std::string(DesignTable()[i].name)] = d[i];
  return j;
}

std::vector<std::string_view> DesignKeys() {
  std::vector<std::string_view> keys;
  for (const auto& info : DesignTable()) keys.push_back(info.name);
  return keys;
}

// Edit distance, for "did you mean" in unknown-key warnings.
std::size_t Distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string WithoutFinalPeriod(std::string s) {
  while (!s.empty() && (s.back() == '.' || s.back() == ' ')) s.pop_back();
  return s;
}

// ---------------------------------------------------------------------------------------------------
// Reading.

class Reader {
 public:
  Reader(const JsonDocument& doc, const json& root, std::vector<std::string>* warnings)
      : doc_(doc), root_(root), warnings_(warnings) {}

  // A value of the upgraded document that came from elsewhere in the file's own version: messages
  // name and locate the original.
  void Alias(const Pointer& now, const Pointer& in_file) { aliases_[now.to_string()] = in_file; }

  const json& At(const Pointer& p) const { return root_.at(p); }

  [[noreturn]] void Fail(const Pointer& p, const std::string& problem) const {
    const Pointer shown = Shown(p);
    const TextPosition pos = doc_.PositionOf(shown);
    const std::string path = JsonDocument::PathOf(shown);
    const std::string text = WithoutFinalPeriod(problem);
    throw SessionError(
        fmt::format("{}, {} (line {}:{}): {}.", doc_.what(), path, pos.line, pos.column, text),
        path, text);
  }

  void Warn(const Pointer& p, const std::string& problem) const {
    if (!warnings_) return;
    if (warned_ >= kMaxWarnings) {
      ++suppressed_;
      return;
    }
    ++warned_;
    const Pointer shown = Shown(p);
    const TextPosition pos = doc_.PositionOf(shown);
    warnings_->push_back(fmt::format("{}, {} (line {}:{}): {}.", doc_.what(),
                                     JsonDocument::PathOf(shown), pos.line, pos.column,
                                     WithoutFinalPeriod(problem)));
  }

  void FinishWarnings() const {
    if (warnings_ && suppressed_ > 0) {
      warnings_->push_back(
          fmt::format("{}: {} more warnings like these were not shown.", doc_.what(), suppressed_));
    }
  }

  // `p` must be an object with every required key; unknown keys are warned about (and dropped,
  // since nothing reads them).
  void Object(const Pointer& p, const std::vector<std::string_view>& required,
              const std::vector<std::string_view>& optional = {}) const {
    const json& v = At(p);
    if (!v.is_object()) Fail(p, fmt::format("must be an object, not {}", JsonTypeName(v)));
    for (std::string_view k : required) {
      if (!v.contains(k)) Fail(p, fmt::format("the required key \"{}\" is missing", k));
    }
    for (const auto& item : v.items()) {
      const std::string& key = item.key();
      const auto known = [&](std::string_view k) { return k == key; };
      if (std::any_of(required.begin(), required.end(), known) ||
          std::any_of(optional.begin(), optional.end(), known)) {
        continue;
      }
      if (!warnings_ || warned_ >= kMaxWarnings) {
        Warn(p / key, "");  // counted, not shown: no need for a suggestion
        continue;
      }
      std::string_view best;
      std::size_t best_distance = SIZE_MAX;
      for (const auto* list : {&required, &optional}) {
        for (std::string_view k : *list) {
          const std::size_t d = Distance(key, k);
          if (d < best_distance) {
            best_distance = d;
            best = k;
          }
        }
      }
      const bool close =
          !best.empty() && best_distance <= std::max<std::size_t>(2, best.size() / 3);
      Warn(p / key,
           fmt::format("unknown key \"{}\" ignored{}; it will not be saved", key,
                       close ? fmt::format(" (did you mean \"{}\"?)", best) : std::string()));
    }
  }

  double Number(const Pointer& p, double max_abs) const {
    const json& v = At(p);
    if (!v.is_number()) Fail(p, fmt::format("must be a number, not {}", JsonTypeName(v)));
    const double x = v.get<double>();
    if (!std::isfinite(x)) Fail(p, "must be a finite number");
    if (std::abs(x) > max_abs)
      Fail(p, fmt::format("the value {:g} is absurd (larger in size than {:g})", x, max_abs));
    return x;
  }

  long long Integer(const Pointer& p, long long lo, long long hi) const {
    const json& v = At(p);
    if (!v.is_number_integer()) {
      Fail(p, fmt::format("must be an integer, not {}",
                          v.is_number() ? fmt::format("{}", v.dump()) : JsonTypeName(v)));
    }
    if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(hi)) {
      Fail(p, fmt::format("must be an integer between {} and {}, not {}", lo, hi, v.dump()));
    }
    const long long x = v.is_number_unsigned() ? static_cast<long long>(v.get<std::uint64_t>())
                                               : v.get<long long>();
    if (x < lo || x > hi)
      Fail(p, fmt::format("must be an integer between {} and {}, not {}", lo, hi, x));
    return x;
  }

  bool Bool(const Pointer& p) const {
    const json& v = At(p);
    if (!v.is_boolean()) Fail(p, fmt::format("must be true or false, not {}", JsonTypeName(v)));
    return v.get<bool>();
  }

  std::string String(const Pointer& p) const {
    const json& v = At(p);
    if (!v.is_string()) Fail(p, fmt::format("must be a string, not {}", JsonTypeName(v)));
    return v.get<std::string>();
  }

 private:
  Pointer Shown(const Pointer& p) const {
    if (const auto it = aliases_.find(p.to_string()); it != aliases_.end()) return it->second;
    return p;
  }

  const JsonDocument& doc_;
  const json& root_;
  std::vector<std::string>* warnings_;
  std::unordered_map<std::string, Pointer> aliases_;
  mutable std::size_t warned_ = 0;
  mutable std::size_t suppressed_ = 0;
};

template <class S, std::size_t N>
void ReadFields(const Reader& r, const Pointer& p, S& s, const std::array<Field<S>, N>& fields) {
  for (const auto& f : fields) {
    const Pointer fp = p / std::string(f.key);
    std::visit(
        [&](auto m) {
          using T = std::remove_cvref_t<decltype(s.*m)>;
          if constexpr (std::is_same_v<T, double>) {
            s.*m = r.Number(fp, kMaxParameterMagnitude);
          } else if constexpr (std::is_same_v<T, int>) {
            const auto limit = static_cast<long long>(kMaxParameterMagnitude);
            s.*m = static_cast<int>(r.Integer(fp, -limit, limit));
          } else if constexpr (std::is_same_v<T, bool>) {
            s.*m = r.Bool(fp);
          } else {
            s.*m = r.String(fp);
          }
        },
        f.member);
  }
}

template <class S, std::size_t N>
void ReadFieldObject(const Reader& r, const Pointer& p, S& s,
                     const std::array<Field<S>, N>& fields) {
  r.Object(p, KeysOf(fields));
  ReadFields(r, p, s, fields);
}

// A value and the ways to undo one of its parts: when `validate` rejects the value, the part whose
// reset changes the complaint is the one the complaint is about, and the message points at it.
template <class T>
struct Reset {
  Pointer where;
  std::function<void(T&)> apply;
};

template <class T>
void CheckWith(const Reader& r, const Pointer& whole, const T& value,
               const std::function<void(const T&)>& validate, const std::vector<Reset<T>>& resets) {
  std::string message;
  try {
    validate(value);
    return;
  } catch (const std::exception& e) {
    message = e.what();
  }
  for (const Reset<T>& reset : resets) {
    T copy = value;
    reset.apply(copy);
    try {
      validate(copy);
    } catch (const std::exception& e) {
      if (message == e.what()) continue;
    }
    r.Fail(reset.where, message);
  }
  r.Fail(whole, message);
}

template <class S, std::size_t N>
std::vector<Reset<S>> FieldResets(const Pointer& p, const std::array<Field<S>, N>& fields,
                                  const S& defaults) {
  std::vector<Reset<S>> out;
  for (const auto& f : fields) {
    out.push_back({p / std::string(f.key), [f, defaults](S& s) {
                     std::visit([&](auto m) { s.*m = defaults.*m; }, f.member);
                   }});
  }
  return out;
}

template <class G, std::size_t N>
void AddGroupResets(std::vector<Reset<Aircraft>>& out, const Pointer& p, G Aircraft::*group,
                    const std::array<Field<G>, N>& fields) {
  for (const auto& r : FieldResets(p, fields, Aircraft{}.*group)) {
    out.push_back({r.where, [group, apply = r.apply](Aircraft& a) { apply(a.*group); }});
  }
}

Aircraft ReadAircraft(const Reader& r, const Pointer& p) {
  std::vector<std::string_view> keys = {"name", "azimuth_samples"};
  keys.insert(keys.end(), kAircraftGroups.begin(), kAircraftGroups.end());
  r.Object(p, keys);
  Aircraft a;
  a.name = r.String(p / "name");
  a.azimuth_samples = static_cast<int>(r.Integer(p / "azimuth_samples", 0, 1 << 20));
  ReadFieldObject(r, p / "rotor", a.rotor, kRotorFields);
  ReadFieldObject(r, p / "tail_rotor", a.tail_rotor, kTailRotorFields);
  ReadFieldObject(r, p / "fuselage", a.fuselage, kFuselageFields);
  r.Object(p / "fcs", KeysOf(kFcsFields), KeysOf(kFcsCompensationFields));
  ReadFields(r, p / "fcs", a.fcs, kFcsFields);
  for (const auto& f : kFcsCompensationFields) {
    if (r.At(p / "fcs").contains(f.key)) {
      ReadFields(r, p / "fcs", a.fcs, std::array<Field<FcsParameters>, 1>{f});
    }
  }
  ReadFieldObject(r, p / "environment", a.environment, kEnvironmentFields);
  std::vector<Reset<Aircraft>> resets;
  AddGroupResets(resets, p / "rotor", &Aircraft::rotor, kRotorFields);
  AddGroupResets(resets, p / "tail_rotor", &Aircraft::tail_rotor, kTailRotorFields);
  AddGroupResets(resets, p / "fuselage", &Aircraft::fuselage, kFuselageFields);
  AddGroupResets(resets, p / "fcs", &Aircraft::fcs, kFcsFields);
  AddGroupResets(resets, p / "fcs", &Aircraft::fcs, kFcsCompensationFields);
  AddGroupResets(resets, p / "environment", &Aircraft::environment, kEnvironmentFields);
  resets.push_back(
      {p / "azimuth_samples", [](Aircraft& x) { x.azimuth_samples = Aircraft{}.azimuth_samples; }});
  CheckWith<Aircraft>(
      r, p, a, [](const Aircraft& x) { ValidateAircraft(x); }, resets);
  return a;
}

std::vector<Reset<Design>> DesignResets(const Pointer& p,
                                        const std::function<double(int)>& value_of) {
  std::vector<Reset<Design>> out;
  for (int i = 0; i < kNumDesignVariables; ++i) {
    out.push_back(
        {p / std::string(DesignTable()[i].name), [i, value_of](Design& d) { d[i] = value_of(i); }});
  }
  return out;
}

// A design object: every variable, each a number of sane size the model can use.
Design ReadDesign(const Reader& r, const Pointer& p) {
  r.Object(p, DesignKeys());
  Design d;
  for (int i = 0; i < kNumDesignVariables; ++i) {
    d[i] = r.Number(p / std::string(DesignTable()[i].name), kMaxParameterMagnitude);
  }
  const Design defaults = DefaultDesign();
  CheckWith<Design>(
      r, p, d, [](const Design& x) { ValidateDesignPhysics(x); },
      DesignResets(p, [&](int i) { return defaults[i]; }));
  return d;
}

DesignBounds ReadBounds(const Reader& r, const Pointer& p) {
  r.Object(p, DesignKeys());
  DesignBounds b;
  std::vector<Reset<DesignBounds>> resets;
  const DesignBounds defaults = DesignBounds::Default();
  for (int i = 0; i < kNumDesignVariables; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Pointer vp = p / std::string(DesignTable()[i].name);
    r.Object(vp, {"lower", "upper"});
    b.lower[k] = r.Number(vp / "lower", kMaxParameterMagnitude);
    b.upper[k] = r.Number(vp / "upper", kMaxParameterMagnitude);
    resets.push_back({vp, [k, defaults](DesignBounds& x) {
                        x.lower[k] = defaults.lower[k];
                        x.upper[k] = defaults.upper[k];
                      }});
  }
  CheckWith<DesignBounds>(
      r, p, b, [](const DesignBounds& x) { x.Validate(); }, resets);
  return b;
}

ProblemSettings ReadProblem(const Reader& r, const Pointer& p) {
  r.Object(p, {"maneuvers", "objective", "constraints"});
  ProblemSettings s;
  const ProblemSettings defaults;
  ReadFieldObject(r, p / "maneuvers", s.maneuvers, kManeuverFields);
  CheckWith<ManeuverSettings>(
      r, p / "maneuvers", s.maneuvers, [](const ManeuverSettings& x) { x.Validate(); },
      FieldResets(p / "maneuvers", kManeuverFields, defaults.maneuvers));
  ReadFieldObject(r, p / "objective", s.objective, kObjectiveFields);
  CheckWith<ObjectiveSettings>(
      r, p / "objective", s.objective, [](const ObjectiveSettings& x) { x.Validate(); },
      FieldResets(p / "objective", kObjectiveFields, defaults.objective));
  ReadFieldObject(r, p / "constraints", s.constraints, kConstraintFields);
  CheckWith<ConstraintSettings>(
      r, p / "constraints", s.constraints, [](const ConstraintSettings& x) { x.Validate(); },
      FieldResets(p / "constraints", kConstraintFields, defaults.constraints));
  return s;
}

GradientMethod ReadGradientMethod(const Reader& r, const Pointer& p) {
  const std::string name = r.String(p);
  if (const auto m = ParseGradientMethod(name)) return *m;
  std::string list;
  for (int i = 0; i < kNumGradientMethods; ++i) {
    list += (i ? ", " : "") + std::string(ToString(static_cast<GradientMethod>(i)));
  }
  r.Fail(p, fmt::format("unknown gradient method \"{}\" (expected one of: {})", name, list));
}

OptimizerSettings ReadOptimizer(const Reader& r, const Pointer& p) {
  std::vector<std::string_view> keys = KeysOf(kOptimizerFields);
  keys.insert(keys.end(), kOptimizerExtraKeys.begin(), kOptimizerExtraKeys.end());
  r.Object(p, keys, {kFitWeightingKey, kEffortGradientKey});
  OptimizerSettings s;
  const std::string algorithm = r.String(p / "algorithm");
  if (const auto a = ParseAlgorithm(algorithm)) {
    s.algorithm = *a;
  } else {
    r.Fail(
        p / "algorithm",
        fmt::format("unknown algorithm \"{}\" (expected one of: slsqp, ccsa, cobyla)", algorithm));
  }
  s.roll_quickness_gradient = ReadGradientMethod(r, p / "roll_quickness_gradient");
  s.pitch_quickness_gradient = ReadGradientMethod(r, p / "pitch_quickness_gradient");
  if (r.At(p).contains(kFitWeightingKey)) {
    const Pointer wp = p / std::string(kFitWeightingKey);
    const std::string name = r.String(wp);
    if (const auto w = ParseFitWeighting(name)) {
      s.fit_weighting = *w;
    } else {
      r.Fail(wp, fmt::format("unknown fit weighting \"{}\" (expected one of: {})", name, FitWeightingChoices()));
    }
  }
  // Optional: files written before the setting existed get the default, the nonlinear effort gradient.
  if (r.At(p).contains(kEffortGradientKey)) {
    const Pointer ep = p / std::string(kEffortGradientKey);
    const std::string name = r.String(ep);
    if (const auto e = ParseEffortGradient(name)) {
      s.effort_gradient = *e;
    } else {
      r.Fail(ep, fmt::format("unknown effort gradient \"{}\" (expected one of: nonlinear, linearized)",
                             name));
    }
  }
  ReadFields(r, p, s, kOptimizerFields);
  const Pointer fp = p / "frozen";
  const json& frozen = r.At(fp);
  if (!frozen.is_array()) {
    r.Fail(fp,
           fmt::format("must be an array of design variable names, not {}", JsonTypeName(frozen)));
  }
  for (std::size_t i = 0; i < frozen.size(); ++i) {
    const std::string name = r.String(fp / i);
    const auto v = FindDesignVariable(name);
    if (!v) r.Fail(fp / i, fmt::format("\"{}\" is not a design variable", name));
    auto& flag = s.frozen[static_cast<std::size_t>(*v)];
    if (flag) r.Fail(fp / i, fmt::format("\"{}\" is listed twice", name));
    flag = true;
  }
  CheckWith<OptimizerSettings>(
      r, p, s, [](const OptimizerSettings& x) { x.Validate(); },
      FieldResets(p, kOptimizerFields, OptimizerSettings{}));
  return s;
}

IterationRecord ReadRecord(const Reader& r, const Pointer& p) {
  r.Object(p, {kRecordKeys.begin(), kRecordKeys.end()}, {kFallbacksKey});
  IterationRecord rec;
  rec.k = static_cast<int>(r.Integer(p / "k", 0, INT_MAX));
  rec.kind = r.String(p / "kind");
  rec.accepted = r.Bool(p / "accepted");
  {
    // A recorded design may lie outside today's bounds, but the model must have been able to use
    // it.
    const Pointer dp = p / "design";
    r.Object(dp, DesignKeys());
    for (int i = 0; i < kNumDesignVariables; ++i) {
      rec.design[i] = r.Number(dp / std::string(DesignTable()[i].name), kMaxParameterMagnitude);
    }
    const Design defaults = DefaultDesign();
    CheckWith<Design>(
        r, dp, rec.design, [](const Design& x) { ValidateDesignPhysics(x); },
        DesignResets(dp, [&](int i) { return defaults[i]; }));
  }
  rec.objective = r.Number(p / "objective", kMaxResultMagnitude);
  rec.control_effort = r.Number(p / "control_effort_deg2_s", kMaxResultMagnitude);
  rec.max_violation = r.Number(p / "max_violation", kMaxResultMagnitude);
  rec.feasible = r.Bool(p / "feasible");
  rec.phase = r.String(p / "phase");
  const Pointer cp = p / "constraints";
  const json& g = r.At(cp);
  if (!g.is_array())
    r.Fail(cp, fmt::format("must be an array of constraint values, not {}", JsonTypeName(g)));
  if (g.size() > kMaxConstraintValues) {
    r.Fail(cp, fmt::format("has {} values, more than the {} a record can hold", g.size(),
                           kMaxConstraintValues));
  }
  for (std::size_t i = 0; i < g.size(); ++i)
    rec.constraints.push_back(r.Number(cp / i, kMaxResultMagnitude));
  rec.gradient_method = r.String(p / "gradient_method");
  rec.function_evaluations = static_cast<int>(r.Integer(p / "function_evaluations", 0, INT_MAX));
  rec.gradient_evaluations = static_cast<int>(r.Integer(p / "gradient_evaluations", 0, INT_MAX));
  rec.wall_time_s = r.Number(p / "wall_time_s", kMaxResultMagnitude);
  if (rec.wall_time_s < 0) r.Fail(p / "wall_time_s", "a wall time cannot be negative");
  rec.note = r.String(p / "note");
  if (r.At(p).contains(kFallbacksKey)) {
    const Pointer fp = p / std::string(kFallbacksKey);
    const json& f = r.At(fp);
    if (!f.is_array()) {
      r.Fail(fp, fmt::format("must be an array of gradient fallbacks, not {}", JsonTypeName(f)));
    }
    if (f.size() > kMaxFallbacks) {
      r.Fail(fp, fmt::format("has {} entries, more than the {} a record can hold", f.size(),
                             kMaxFallbacks));
    }
    for (std::size_t i = 0; i < f.size(); ++i) {
      r.Object(fp / i, {kFallbackKeys.begin(), kFallbackKeys.end()});
      rec.fallbacks.push_back({r.String(fp / i / "constraint"), r.String(fp / i / "method"),
                               r.String(fp / i / "reason")});
    }
  }
  return rec;
}

struct ChartRequirement {
  std::string_view key;
  std::string ConstraintSettings::*id;
  hq::Axis axis;
  hq::ChartKind kind;
  std::string_view constraint;
};

const std::array<ChartRequirement, 4> kChartRequirements = {{
    {"roll_quickness_chart", &ConstraintSettings::roll_quickness_chart, hq::Axis::kRoll,
     hq::ChartKind::kQuickness, "roll quickness"},
    {"pitch_quickness_chart", &ConstraintSettings::pitch_quickness_chart, hq::Axis::kPitch,
     hq::ChartKind::kQuickness, "pitch quickness"},
    {"roll_bandwidth_chart", &ConstraintSettings::roll_bandwidth_chart, hq::Axis::kRoll,
     hq::ChartKind::kBandwidth, "roll bandwidth"},
    {"pitch_bandwidth_chart", &ConstraintSettings::pitch_bandwidth_chart, hq::Axis::kPitch,
     hq::ChartKind::kBandwidth, "pitch bandwidth"},
}};

// The first constraint whose chart is missing from `charts` or of the wrong axis or kind: its key
// and the problem.
std::optional<std::pair<std::string_view, std::string>> ChartProblem(const ConstraintSettings& s,
                                                                     const hq::ChartSet& charts,
                                                                     std::string_view spec_name) {
  for (const ChartRequirement& req : kChartRequirements) {
    const std::string& id = s.*req.id;
    const hq::Chart* chart = charts.Find(id);
    if (!chart) {
      std::string known;
      for (const auto& c : charts.charts()) known += (known.empty() ? "" : ", ") + c.id;
      return std::pair{req.key,
                       fmt::format("chart \"{}\" is not in {} (it has: {})", id, spec_name, known)};
    }
    if (chart->axis != req.axis || chart->kind != req.kind) {
      return std::pair{
          req.key, fmt::format("chart \"{}\" is a {} {} chart; the {} constraint needs a {} chart",
                               id, hq::ToString(chart->axis), hq::ToString(chart->kind),
                               req.constraint, req.constraint)};
    }
  }
  return std::nullopt;
}

// The compiled-in specification, parsed once: it is as constant as DesignTable(), and parsing it
// took three quarters of the time of reading a session.
const hq::ChartSet& BuiltInCharts() {
  static const hq::ChartSet charts = LoadBuiltInSpec();
  return charts;
}

// A version-1 design: an array of the nine values in X order. Converts it in place to the version-2
// object and records where each value came from.
void UpgradeDesignArray(Reader& r, json& root, const Pointer& p) {
  const json& v = root.at(p);
  if (!v.is_array() || v.size() != static_cast<std::size_t>(kNumDesignVariables)) {
    r.Fail(p,
           fmt::format("a version 1 design must be an array of the {} values X1..X{}, not {}",
                       kNumDesignVariables, kNumDesignVariables,
                       v.is_array() ? fmt::format("an array of {}", v.size()) : JsonTypeName(v)));
  }
  json object = json::object();
  for (int i = 0; i < kNumDesignVariables; ++i) {
    const std::string name(DesignTable()[i].name);
    object[name] = v[static_cast<std::size_t>(i)];
    r.Alias(p / name, p / static_cast<std::size_t>(i));
  }
  root[p] = std::move(object);
}

// Version 1 -> 2 (see the header): designs become objects, the bounds and the initial design are
// added, a record's "control_effort" becomes "control_effort_deg2_s".
void UpgradeV1ToV2(Reader& r, json& root) {
  for (std::string_view added : {"bounds", "initial_design", "links"}) {
    if (root.contains(added)) {
      r.Warn(Pointer("/" + std::string(added)),
             fmt::format("unknown key \"{}\" in a version 1 session ignored; it will not be saved",
                         added));
    }
  }
  root.erase("links");
  if (!root.contains("design")) r.Fail(Pointer(), "the required key \"design\" is missing");
  UpgradeDesignArray(r, root, Pointer("/design"));
  root["initial_design"] = root["design"];
  for (int i = 0; i < kNumDesignVariables; ++i) {
    const std::string name(DesignTable()[i].name);
    r.Alias(Pointer("/initial_design") / name, Pointer("/design") / static_cast<std::size_t>(i));
  }
  r.Alias(Pointer("/initial_design"), Pointer("/design"));
  const DesignBounds b = DesignBounds::Default();
  json bounds = json::object();
  for (int i = 0; i < kNumDesignVariables; ++i) {
    const auto k = static_cast<std::size_t>(i);
    bounds[std::string(DesignTable()[i].name)] = {{"lower", b.lower[k]}, {"upper", b.upper[k]}};
  }
  root["bounds"] = std::move(bounds);
  if (root.contains("history") && root["history"].is_array()) {
    for (std::size_t i = 0; i < root["history"].size(); ++i) {
      const Pointer rp = Pointer("/history") / i;
      json& rec = root[rp];
      if (!rec.is_object()) continue;  // the version-2 reader says what is wrong with it
      if (rec.contains("design")) UpgradeDesignArray(r, root, rp / "design");
      json& rec2 = root[rp];
      if (rec2.contains("control_effort")) {
        rec2["control_effort_deg2_s"] = rec2["control_effort"];
        rec2.erase("control_effort");
        r.Alias(rp / "control_effort_deg2_s", rp / "control_effort");
      }
    }
  }
  root["version"] = 2;
}

// One upgrade step per version: kUpgrades[v - kOldestSessionVersion] turns version v into v + 1.
using UpgradeStep = void (*)(Reader&, json&);
const std::array<UpgradeStep, kSessionVersion - kOldestSessionVersion> kUpgrades = {&UpgradeV1ToV2};

Session ReadSession(Reader& r, const json& root) {
  const Pointer top;
  r.Object(top, {kTopRequired.begin(), kTopRequired.end()},
           {kTopOptional.begin(), kTopOptional.end()});
  Session s;
  s.name = r.String(Pointer("/name"));
  s.aircraft = ReadAircraft(r, Pointer("/aircraft"));
  s.bounds = ReadBounds(r, Pointer("/bounds"));
  s.design = ReadDesign(r, Pointer("/design"));
  {
    const DesignBounds bounds = s.bounds;
    CheckWith<Design>(
        r, Pointer("/design"), s.design, [bounds](const Design& d) { ValidateDesign(d, bounds); },
        DesignResets(Pointer("/design"), [&](int i) {
          const auto k = static_cast<std::size_t>(i);
          return 0.5 * (bounds.lower[k] + bounds.upper[k]);
        }));
  }
  s.initial_design = ReadDesign(r, Pointer("/initial_design"));
  if (root.contains("links")) {
    const Pointer lp("/links");
    r.Object(lp, {}, DesignKeys());
    for (int i = 0; i < kNumDesignVariables; ++i) {
      const std::string name(DesignTable()[i].name);
      if (root["links"].contains(name)) s.links[static_cast<std::size_t>(i)] = r.String(lp / name);
    }
  }
  if (root.contains("spec_file") && !root["spec_file"].is_null()) {
    const std::string path = r.String(Pointer("/spec_file"));
    if (path.empty())
      r.Fail(Pointer("/spec_file"),
             "must be a file path or null (the built-in spec only), not empty");
    if (path.find('\0') != std::string::npos)
      r.Fail(Pointer("/spec_file"), "a file path cannot contain a NUL character");
    s.spec_file = path;
  }
  s.problem = ReadProblem(r, Pointer("/problem"));
  if (!s.spec_file) {
    // Without a custom spec the charts are known now; with one, ResolveCharts checks them.
    if (const auto problem =
            ChartProblem(s.problem.constraints, BuiltInCharts(), "the built-in specification")) {
      r.Fail(Pointer("/problem/constraints") / std::string(problem->first), problem->second);
    }
  }
  s.optimizer = ReadOptimizer(r, Pointer("/optimizer"));
  const Pointer hp("/history");
  const json& history = r.At(hp);
  if (!history.is_array())
    r.Fail(hp, fmt::format("must be an array of records, not {}", JsonTypeName(history)));
  s.history.reserve(history.size());
  for (std::size_t i = 0; i < history.size(); ++i) s.history.push_back(ReadRecord(r, hp / i));
  if (root.contains("notes")) s.notes = r.String(Pointer("/notes"));
  if (root.contains("view")) {
    const json& view = r.At(Pointer("/view"));
    if (!view.is_object()) {
      r.Fail(Pointer("/view"), fmt::format("must be an object (the workbench's view state), not {}",
                                           JsonTypeName(view)));
    }
    s.view = view;
  }
  return s;
}

// ---------------------------------------------------------------------------------------------------
// Writing.

OrderedJson RecordToOrderedJson(const IterationRecord& rec) {
  OrderedJson j = OrderedJson::object();
  j["k"] = rec.k;
  j["kind"] = rec.kind;
  j["accepted"] = rec.accepted;
  j["design"] = DesignToJson(rec.design);
  j["objective"] = rec.objective;
  j["control_effort_deg2_s"] = rec.control_effort;
  j["max_violation"] = rec.max_violation;
  j["feasible"] = rec.feasible;
  j["phase"] = rec.phase;
  j["constraints"] = rec.constraints;
  j["gradient_method"] = rec.gradient_method;
  j["function_evaluations"] = rec.function_evaluations;
  j["gradient_evaluations"] = rec.gradient_evaluations;
  j["wall_time_s"] = rec.wall_time_s;
  j["note"] = rec.note;
  if (!rec.fallbacks.empty()) {
    OrderedJson f = OrderedJson::array();
    for (const GradientFallback& fb : rec.fallbacks) {
      OrderedJson e = OrderedJson::object();
      e["constraint"] = fb.constraint;
      e["method"] = fb.method;
      e["reason"] = fb.reason;
      f.push_back(std::move(e));
    }
    j[std::string(kFallbacksKey)] = std::move(f);
  }
  return j;
}

OrderedJson OptimizerToJson(const OptimizerSettings& o) {
  OrderedJson opt = OrderedJson::object();
  opt["algorithm"] = ToString(o.algorithm);
  opt["roll_quickness_gradient"] = ToString(o.roll_quickness_gradient);
  opt["pitch_quickness_gradient"] = ToString(o.pitch_quickness_gradient);
  opt[std::string(kFitWeightingKey)] = ToString(o.fit_weighting);
  opt[std::string(kEffortGradientKey)] = ToString(o.effort_gradient);
  const OrderedJson numbers = FieldsToJson(o, kOptimizerFields);
  for (const auto& item : numbers.items()) opt[item.key()] = item.value();
  OrderedJson frozen = OrderedJson::array();
  for (int i = 0; i < kNumDesignVariables; ++i) {
    if (o.frozen[static_cast<std::size_t>(i)]) frozen.push_back(DesignTable()[i].name);
  }
  opt["frozen"] = std::move(frozen);
  return opt;
}

OrderedJson ToJson(const Session& s) {
  OrderedJson j = OrderedJson::object();
  j["format"] = kSessionFormat;
  j["version"] = kSessionVersion;
  j["name"] = s.name;
  OrderedJson a = OrderedJson::object();
  a["name"] = s.aircraft.name;
  a["azimuth_samples"] = s.aircraft.azimuth_samples;
  a["rotor"] = FieldsToJson(s.aircraft.rotor, kRotorFields);
  a["tail_rotor"] = FieldsToJson(s.aircraft.tail_rotor, kTailRotorFields);
  a["fuselage"] = FieldsToJson(s.aircraft.fuselage, kFuselageFields);
  a["fcs"] = FieldsToJson(s.aircraft.fcs, kFcsFields);
  a["fcs"].update(FieldsToJson(s.aircraft.fcs, kFcsCompensationFields));
  a["environment"] = FieldsToJson(s.aircraft.environment, kEnvironmentFields);
  j["aircraft"] = std::move(a);
  j["design"] = DesignToJson(s.design);
  j["initial_design"] = DesignToJson(s.initial_design);
  OrderedJson bounds = OrderedJson::object();
  OrderedJson links = OrderedJson::object();
  for (int i = 0; i < kNumDesignVariables; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const std::string name(DesignTable()[i].name);
    bounds[name] = OrderedJson{{"lower", s.bounds.lower[k]}, {"upper", s.bounds.upper[k]}};
    links[name] = s.links[k];
  }
  j["bounds"] = std::move(bounds);
  j["links"] = std::move(links);
  j["spec_file"] = s.spec_file ? OrderedJson(*s.spec_file) : OrderedJson(nullptr);
  OrderedJson problem = OrderedJson::object();
  problem["maneuvers"] = FieldsToJson(s.problem.maneuvers, kManeuverFields);
  problem["objective"] = FieldsToJson(s.problem.objective, kObjectiveFields);
  problem["constraints"] = FieldsToJson(s.problem.constraints, kConstraintFields);
  j["problem"] = std::move(problem);
  j["optimizer"] = OptimizerToJson(s.optimizer);
  OrderedJson history = OrderedJson::array();
  for (const IterationRecord& rec : s.history) history.push_back(RecordToOrderedJson(rec));
  j["history"] = std::move(history);
  j["notes"] = s.notes;
  j["view"] = OrderedJson(s.view);
  return j;
}

// The first value nlohmann would write but the reader could not take back: a non-finite number, a
// string (or key) that is not UTF-8, nesting too deep. Recursion is bounded by the depth check.
std::optional<std::pair<Pointer, std::string>> Unwritable(const OrderedJson& v, const Pointer& p,
                                                          int depth) {
  if (v.is_number_float() && !std::isfinite(v.get<double>())) {
    return std::pair{p, fmt::format("is not a finite number ({})", v.get<double>())};
  }
  if (v.is_string() && FirstInvalidUtf8(v.get_ref<const std::string&>())) {
    return std::pair{p, std::string("is not valid UTF-8 text")};
  }
  if (v.is_structured() && depth >= kMaxJsonDepth) {
    return std::pair{
        p, fmt::format("nests arrays and objects more than {} levels deep", kMaxJsonDepth)};
  }
  if (v.is_object()) {
    for (const auto& item : v.items()) {
      if (FirstInvalidUtf8(item.key()))
        return std::pair{p, std::string("has a key that is not valid UTF-8 text")};
      if (auto bad = Unwritable(item.value(), p / item.key(), depth + 1)) return bad;
    }
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (auto bad = Unwritable(v[i], p / i, depth + 1)) return bad;
    }
  }
  return std::nullopt;
}

[[noreturn]] void ThrowUnserializable(const std::string& path, const std::string& problem) {
  throw SessionError(
      fmt::format("The session cannot be written: {} {}.", path, WithoutFinalPeriod(problem)), path,
      WithoutFinalPeriod(problem));
}

void CheckWritable(const OrderedJson& j, const Pointer& base) {
  if (auto bad = Unwritable(j, base, 0))
    ThrowUnserializable(JsonDocument::PathOf(bad->first), bad->second);
}

}  // namespace

std::array<std::string, kNumDesignVariables> Session::DefaultLinks() {
  std::array<std::string, kNumDesignVariables> links;
  for (int i = 0; i < kNumDesignVariables; ++i)
    links[static_cast<std::size_t>(i)] = std::string(DesignTable()[i].link);
  return links;
}

bool SameRecord(const IterationRecord& a, const IterationRecord& b) {
  auto same_design = [](const Design& x, const Design& y) {
    for (int i = 0; i < kNumDesignVariables; ++i) {
      if (!SameDouble(x[i], y[i])) return false;
    }
    return true;
  };
  if (a.constraints.size() != b.constraints.size()) return false;
  for (std::size_t i = 0; i < a.constraints.size(); ++i) {
    if (!SameDouble(a.constraints[i], b.constraints[i])) return false;
  }
  return a.k == b.k && a.kind == b.kind && a.accepted == b.accepted &&
         same_design(a.design, b.design) && SameDouble(a.objective, b.objective) &&
         SameDouble(a.control_effort, b.control_effort) &&
         SameDouble(a.max_violation, b.max_violation) && a.feasible == b.feasible &&
         a.phase == b.phase && a.gradient_method == b.gradient_method &&
         a.function_evaluations == b.function_evaluations &&
         a.gradient_evaluations == b.gradient_evaluations &&
         SameDouble(a.wall_time_s, b.wall_time_s) && a.note == b.note && a.fallbacks == b.fallbacks;
}

bool operator==(const Session& a, const Session& b) {
  auto same_design = [](const Design& x, const Design& y) {
    for (int i = 0; i < kNumDesignVariables; ++i) {
      if (!SameDouble(x[i], y[i])) return false;
    }
    return true;
  };
  for (int i = 0; i < kNumDesignVariables; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!SameDouble(a.bounds.lower[k], b.bounds.lower[k]) ||
        !SameDouble(a.bounds.upper[k], b.bounds.upper[k])) {
      return false;
    }
  }
  if (a.history.size() != b.history.size()) return false;
  for (std::size_t i = 0; i < a.history.size(); ++i) {
    if (!SameRecord(a.history[i], b.history[i])) return false;
  }
  const auto& x = a.aircraft;
  const auto& y = b.aircraft;
  const bool same_aircraft = x.name == y.name && x.azimuth_samples == y.azimuth_samples &&
                             SameFields(x.rotor, y.rotor, kRotorFields) &&
                             SameFields(x.tail_rotor, y.tail_rotor, kTailRotorFields) &&
                             SameFields(x.fuselage, y.fuselage, kFuselageFields) &&
                             SameFields(x.fcs, y.fcs, kFcsFields) &&
                             SameFields(x.fcs, y.fcs, kFcsCompensationFields) &&
                             SameFields(x.environment, y.environment, kEnvironmentFields);
  const bool same_problem =
      SameFields(a.problem.maneuvers, b.problem.maneuvers, kManeuverFields) &&
      SameFields(a.problem.objective, b.problem.objective, kObjectiveFields) &&
      SameFields(a.problem.constraints, b.problem.constraints, kConstraintFields);
  const auto& o = a.optimizer;
  const auto& q = b.optimizer;
  const bool same_optimizer = o.algorithm == q.algorithm &&
                              o.roll_quickness_gradient == q.roll_quickness_gradient &&
                              o.pitch_quickness_gradient == q.pitch_quickness_gradient &&
                              o.fit_weighting == q.fit_weighting &&
                              o.effort_gradient == q.effort_gradient && o.frozen == q.frozen && SameFields(o, q, kOptimizerFields);
  return a.name == b.name && same_aircraft && same_design(a.design, b.design) &&
         same_design(a.initial_design, b.initial_design) && a.links == b.links &&
         a.spec_file == b.spec_file && same_problem && same_optimizer && a.notes == b.notes &&
         a.view == b.view;
}

const std::vector<std::string>& PresetNames() {
  static const std::vector<std::string> names = {"bo105-hover", "paper-table2-initial"};
  return names;
}

Session MakePreset(std::string_view name) {
  Session s;
  s.name = std::string(name);
  if (name == "bo105-hover") {
    s.design = DefaultDesign();
  } else if (name == "paper-table2-initial") {
    s.design = PaperTable2InitialDesign();
  } else {
    throw std::invalid_argument(fmt::format(
        "unknown preset \"{}\" (the presets are bo105-hover and paper-table2-initial).", name));
  }
  s.initial_design = s.design;
  return s;
}

ParsedSession ParseSession(std::string_view text, const std::string& source_name) {
  const std::string what = fmt::format("Session file '{}'", source_name);
  if (const auto bad = FirstInvalidUtf8(text)) {
    const TextPosition p = JsonDocument::PositionInText(text, *bad);
    throw FileError(fmt::format(
        "{} is not a text file: it holds binary data (invalid UTF-8 at line {}:{}, byte {}), "
        "not a session.",
        what, p.line, p.column, *bad));
  }
  if (const auto nul = text.find('\0'); nul != std::string_view::npos) {
    const TextPosition p = JsonDocument::PositionInText(text, nul);
    throw FileError(fmt::format(
        "{} is not a text file: it holds binary data (a NUL byte at line {}:{}), not a session.",
        what, p.line, p.column));
  }
  const JsonDocument doc(text, what);
  ParsedSession out;
  json root = doc.root();
  Reader r(doc, root, &out.warnings);
  if (const auto& dup = doc.duplicate_key()) {
    r.Fail(*dup, fmt::format("the key \"{}\" appears more than once in this object", dup->back()));
  }
  if (!root.is_object())
    r.Fail(Pointer(), fmt::format("a session must be a JSON object, not {}", JsonTypeName(root)));
  if (!root.contains("format")) {
    r.Fail(Pointer(),
           "the required key \"format\" is missing (this is not a rotorhq session file)");
  }
  const std::string format = r.String(Pointer("/format"));
  if (format != kSessionFormat) {
    r.Fail(Pointer("/format"),
           fmt::format("the format must be \"{}\", not \"{}\"{}", kSessionFormat, format,
                       format == "rotorhq-spec" ? " (this is a spec file)" : ""));
  }
  if (!root.contains("version")) r.Fail(Pointer(), "the required key \"version\" is missing");
  const json& version = root["version"];
  if (!version.is_number_integer()) {
    r.Fail(Pointer("/version"),
           fmt::format("the version must be an integer, not {}",
                       version.is_number() ? version.dump() : JsonTypeName(version)));
  }
  if (version.is_number_unsigned()
          ? version.get<std::uint64_t>() > static_cast<std::uint64_t>(kSessionVersion)
          : version.get<long long>() > kSessionVersion) {
    r.Fail(Pointer("/version"),
           fmt::format("version {} was written by a newer rotorhq (this one reads versions {} to "
                       "{}); open it with a "
                       "newer rotorhq",
                       version.dump(), kOldestSessionVersion, kSessionVersion));
  }
  const long long v = version.get<long long>();
  if (v < kOldestSessionVersion) {
    r.Fail(Pointer("/version"),
           fmt::format("version {} is not a session version (this rotorhq reads versions {} to {})",
                       v, kOldestSessionVersion, kSessionVersion));
  }
  out.file_version = static_cast<int>(v);
  for (long long step = v; step < kSessionVersion; ++step) {
    kUpgrades[static_cast<std::size_t>(step - kOldestSessionVersion)](r, root);
  }
  out.session = ReadSession(r, root);
  r.FinishWarnings();
  return out;
}

nlohmann::ordered_json RecordToJson(const IterationRecord& record) {
  OrderedJson j = RecordToOrderedJson(record);
  CheckWritable(j, Pointer());
  // The journal writes these: they must read back (the same checks as a history entry).
  const std::string text = j.dump();
  const JsonDocument doc(text, "history record");
  Reader r(doc, doc.root(), nullptr);
  try {
    (void)ReadRecord(r, Pointer());
  } catch (const SessionError& e) {
    ThrowUnserializable(e.json_path == "(root)" ? "the record" : "record " + e.json_path,
                        e.problem);
  }
  return j;
}

IterationRecord RecordFromJson(const JsonDocument& doc,
                               const nlohmann::json::json_pointer& pointer) {
  const Reader r(doc, doc.root(), nullptr);
  return ReadRecord(r, pointer);
}

SessionState StateOf(const Session& session) {
  return {session.design, session.optimizer, session.view};
}

namespace {

SessionState ReadState(const Reader& r, const Pointer& p) {
  r.Object(p, {"design", "optimizer", "view"});
  SessionState st;
  st.design = ReadDesign(r, p / "design");
  st.optimizer = ReadOptimizer(r, p / "optimizer");
  const json& view = r.At(p / "view");
  if (!view.is_object()) {
    r.Fail(p / "view", fmt::format("must be an object (the workbench's view state), not {}",
                                   JsonTypeName(view)));
  }
  st.view = view;
  return st;
}

}  // namespace

nlohmann::ordered_json StateToJson(const SessionState& state) {
  OrderedJson j = OrderedJson::object();
  j["design"] = DesignToJson(state.design);
  j["optimizer"] = OptimizerToJson(state.optimizer);
  j["view"] = OrderedJson(state.view.is_object() ? state.view : json::object());
  CheckWritable(j, Pointer());
  const std::string text = j.dump();
  const JsonDocument doc(text, "session state");
  Reader r(doc, doc.root(), nullptr);
  try {
    (void)ReadState(r, Pointer());
  } catch (const SessionError& e) {
    ThrowUnserializable(e.json_path == "(root)" ? "the state" : "state " + e.json_path, e.problem);
  }
  return j;
}

SessionState StateFromJson(const JsonDocument& doc, const nlohmann::json::json_pointer& pointer) {
  const Reader r(doc, doc.root(), nullptr);
  return ReadState(r, pointer);
}

std::string SerializeSession(const Session& session) {
  const OrderedJson j = ToJson(session);
  CheckWritable(j, Pointer());
  std::string text = j.dump(2) + "\n";
  if (text.size() > kMaxSessionFileBytes) {
    ThrowUnserializable("(root)",
                        fmt::format("is {} bytes long, over the {} MiB limit of a session file",
                                    text.size(), kMaxSessionFileBytes >> 20));
  }
  // Read it back with the loader itself: what cannot be loaded, or does not load as the same
  // session, is never written.
  ParsedSession back;
  try {
    back = ParseSession(text, "(being saved)");
  } catch (const SessionError& e) {
    ThrowUnserializable(e.json_path, e.problem);
  } catch (const FileError& e) {
    ThrowUnserializable("(root)", e.what());
  }
  if (!(back.session == session)) {
    ThrowUnserializable(
        "(root)", "does not read back as the same session (an internal error; please report it)");
  }
  return text;
}

hq::ChartSet ResolveCharts(const Session& session, const std::string& session_path) {
  hq::ChartSet charts;
  std::string spec_name = "the built-in specification";
  if (session.spec_file) {
    std::filesystem::path spec(*session.spec_file);
    if (spec.is_relative()) spec = std::filesystem::path(session_path).parent_path() / spec;
    try {
      charts = LoadSpecWithOverrides(spec.string());
    } catch (const FileError& e) {
      std::string inner = e.what();
      if (!inner.empty())
        inner[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(inner[0])));
      throw FileError(fmt::format("Session file '{}', spec_file: {}", session_path, inner));
    }
    spec_name = fmt::format("the built-in specification merged with '{}'", spec.string());
  } else {
    charts = LoadBuiltInSpec();
  }
  if (const auto problem = ChartProblem(session.problem.constraints, charts, spec_name)) {
    throw FileError(fmt::format("Session file '{}', problem.constraints.{}: {}.", session_path,
                                problem->first, problem->second));
  }
  return charts;
}

}  // namespace rotorhq::sessions
