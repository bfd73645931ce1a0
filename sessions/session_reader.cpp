// Reading session documents: one archive that reads any described struct (session_schema.hpp), the
// value types of the document, the validators' checks, and ParseSession.
#include "sessions/session_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <functional>

#include "sessions/session_schema.hpp"

namespace rotorhq::sessions::detail {

using schema::Limits;

namespace {

constexpr std::size_t kMaxConstraintValues = 1000;
constexpr std::size_t kMaxFallbacks = 100;

// ---------------------------------------------------------------------------------------------------
// Locating a validator's complaint: when `validate` rejects a value, the first part whose reset
// changes the complaint is the one it is about, and the message points at it.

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

// One reset per leaf of S, to its value in `defaults`.
template <class S>
std::vector<Reset<S>> LeafResets(const Pointer& p, const S& defaults) {
  std::vector<Reset<S>> out;
  schema::ForEachLeaf(defaults, [&](const auto& path, const auto& value) {
    Pointer where = p;
    for (std::string_view key : path) where = where / std::string(key);
    using T = std::remove_cvref_t<decltype(value)>;
    out.push_back({where, [n = out.size(), value](S& s) {
                     std::size_t i = 0;
                     schema::ForEachLeaf(s, [&](const auto&, auto& member) {
                       if constexpr (std::is_same_v<std::remove_cvref_t<decltype(member)>, T>) {
                         if (i == n) member = value;
                       }
                       ++i;
                     });
                   }});
  });
  return out;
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

std::vector<std::string_view> DesignKeys() {
  std::vector<std::string_view> keys;
  for (const auto& info : DesignTable()) keys.push_back(info.name);
  return keys;
}

// ---------------------------------------------------------------------------------------------------
// The keys of a description, and the archive that reads one.

struct KeysArchive {
  std::vector<std::string_view> required, optional;
  template <class T, class... L>
  void Field(std::string_view key, const T&, L...) {
    required.push_back(key);
  }
  template <class T, class... L>
  void Optional(std::string_view key, const T&, L...) {
    optional.push_back(key);
  }
  template <class S>
  void Object(std::string_view key, const S&) {
    required.push_back(key);
  }
};

// The keys of S, read off its description of one default value.
template <class S>
KeysArchive KeysOfValue(const S& s) {
  KeysArchive a;
  schema::Describe(a, s);
  return a;
}

template <class S>
const KeysArchive& KeysOf() {
  static const S prototype;
  static const KeysArchive keys = KeysOfValue(prototype);
  return keys;
}

// The values of the document, one overload per member type.
void ReadValue(const Reader& r, const Pointer& p, double& v, const Limits& l);
void ReadValue(const Reader& r, const Pointer& p, int& v, const Limits& l);
void ReadValue(const Reader& r, const Pointer& p, bool& v, const Limits&);
void ReadValue(const Reader& r, const Pointer& p, std::string& v, const Limits&);
void ReadValue(const Reader& r, const Pointer& p, Algorithm& v, const Limits&);
void ReadValue(const Reader& r, const Pointer& p, GradientMethod& v, const Limits&);
void ReadValue(const Reader& r, const Pointer& p, FitWeighting& v, const Limits&);
void ReadValue(const Reader& r, const Pointer& p, EffortGradient& v, const Limits&);
void ReadValue(const Reader& r, const Pointer& p, std::array<bool, kNumDesignVariables>& frozen,
               const Limits&);
void ReadValue(const Reader& r, const Pointer& p, Design& d, const Limits&);
void ReadValue(const Reader& r, const Pointer& p, DesignBounds& b, const Limits&);
void ReadValue(const Reader& r, const Pointer& p,
               std::array<std::string, kNumDesignVariables>& links, const Limits&);
void ReadValue(const Reader& r, const Pointer& p, std::optional<std::string>& spec_file,
               const Limits&);
void ReadValue(const Reader& r, const Pointer& p, std::vector<ConstraintSample>& g, const Limits&);
void ReadValue(const Reader& r, const Pointer& p, std::vector<GradientFallback>& f, const Limits&);
void ReadValue(const Reader& r, const Pointer& p, std::vector<IterationRecord>& h, const Limits&);
void ReadValue(const Reader& r, const Pointer& p, Json& view, const Limits&);
void ReadValue(const Reader& r, const Pointer& p, std::vector<SessionStudy>& studies,
               const Limits&);
void ReadValue(const Reader& r, const Pointer& p, std::optional<ProblemSettings>& problem,
               const Limits&);
void ReadValue(const Reader& r, const Pointer& p, ConstraintClasses& classes, const Limits&);
void ReadValue(const Reader& r, const Pointer& p, std::set<std::string, std::less<>>& ids,
               const Limits&);

// The checks of a whole struct once read (the model's validators); none by default.
template <class S>
void Check(const Reader&, const Pointer&, const S&) {}
void Check(const Reader& r, const Pointer& p, const Aircraft& a);
void Check(const Reader& r, const Pointer& p, const ManeuverSettings& s);
void Check(const Reader& r, const Pointer& p, const ObjectiveSettings& s);
void Check(const Reader& r, const Pointer& p, const ConstraintSettings& s);
void Check(const Reader& r, const Pointer& p, const OptimizerSettings& s);
void Check(const Reader& r, const Pointer& p, const Session& s);

template <class S>
void ReadObject(const Reader& r, const Pointer& p, S& s,
                std::vector<std::string_view> required_extra = {});

class ReadArchive {
 public:
  ReadArchive(const Reader& r, Pointer at) : r_(r), at_(std::move(at)) {}
  template <class T>
  void Field(std::string_view key, T& v, const Limits& l = schema::kParameter) {
    ReadValue(r_, at_ / std::string(key), v, l);
  }
  template <class T>
  void Optional(std::string_view key, T& v, const Limits& l = schema::kParameter) {
    if (r_.Has(at_, key)) Field(key, v, l);
  }
  template <class T>
  void Optional(std::string_view key, T& v, const Limits& l, schema::OmitWhen) {
    Optional(key, v, l);
  }
  template <class S>
  void Object(std::string_view key, S& s) {
    ReadObject(r_, at_ / std::string(key), s);
  }

 private:
  const Reader& r_;
  Pointer at_;
};

template <class S>
void ReadObject(const Reader& r, const Pointer& p, S& s,
                std::vector<std::string_view> required_extra) {
  const KeysArchive& keys = KeysOf<S>();
  required_extra.insert(required_extra.end(), keys.required.begin(), keys.required.end());
  r.Object(p, required_extra, keys.optional);
  ReadArchive a(r, p);
  schema::Describe(a, s);
  Check(r, p, s);
}

void ReadValue(const Reader& r, const Pointer& p, double& v, const Limits& l) {
  v = r.Number(p, l.max_abs);
  if (v < l.min) r.Fail(p, std::string(l.below_min));
}

void ReadValue(const Reader& r, const Pointer& p, int& v, const Limits& l) {
  const auto hi = static_cast<long long>(l.max_abs);
  const auto lo = static_cast<long long>(std::max(l.min, -l.max_abs));
  v = static_cast<int>(r.Integer(p, lo, hi));
}

void ReadValue(const Reader& r, const Pointer& p, bool& v, const Limits&) { v = r.Bool(p); }

void ReadValue(const Reader& r, const Pointer& p, std::string& v, const Limits&) {
  v = r.String(p);
}

void ReadValue(const Reader& r, const Pointer& p, Algorithm& v, const Limits&) {
  const std::string name = r.String(p);
  const auto a = ParseAlgorithm(name);
  if (!a) {
    r.Fail(p, fmt::format("unknown algorithm \"{}\" (expected one of: slsqp, ccsa, cobyla)", name));
  }
  v = *a;
}

void ReadValue(const Reader& r, const Pointer& p, GradientMethod& v, const Limits&) {
  const std::string name = r.String(p);
  if (const auto m = ParseGradientMethod(name)) {
    v = *m;
    return;
  }
  std::string list;
  for (int i = 0; i < kNumGradientMethods; ++i) {
    list += (i ? ", " : "") + std::string(ToString(static_cast<GradientMethod>(i)));
  }
  r.Fail(p, fmt::format("unknown gradient method \"{}\" (expected one of: {})", name, list));
}

void ReadValue(const Reader& r, const Pointer& p, FitWeighting& v, const Limits&) {
  const std::string name = r.String(p);
  const auto w = ParseFitWeighting(name);
  if (!w) {
    r.Fail(p, fmt::format("unknown fit weighting \"{}\" (expected one of: {})", name,
                          FitWeightingChoices()));
  }
  v = *w;
}

void ReadValue(const Reader& r, const Pointer& p, EffortGradient& v, const Limits&) {
  const std::string name = r.String(p);
  const auto e = ParseEffortGradient(name);
  if (!e) {
    r.Fail(p, fmt::format("unknown effort gradient \"{}\" (expected one of: nonlinear, linearized)",
                          name));
  }
  v = *e;
}

void ReadValue(const Reader& r, const Pointer& p, std::array<bool, kNumDesignVariables>& frozen,
               const Limits&) {
  const Json& list = r.At(p);
  if (!list.is_array()) {
    r.Fail(p, fmt::format("must be an array of design variable names, not {}", JsonTypeName(list)));
  }
  frozen = {};
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string name = r.String(p / i);
    const auto v = FindDesignVariable(name);
    if (!v) r.Fail(p / i, fmt::format("\"{}\" is not a design variable", name));
    auto& flag = frozen[static_cast<std::size_t>(*v)];
    if (flag) r.Fail(p / i, fmt::format("\"{}\" is listed twice", name));
    flag = true;
  }
}

// A design object: every variable, each a number of sane size the model can use.
void ReadValue(const Reader& r, const Pointer& p, Design& d, const Limits&) {
  r.Object(p, DesignKeys());
  for (int i = 0; i < kNumDesignVariables; ++i) {
    d[i] = r.Number(p / std::string(DesignTable()[i].name), kMaxParameterMagnitude);
  }
  const Design defaults = DefaultDesign();
  CheckWith<Design>(
      r, p, d, [](const Design& x) { ValidateDesignPhysics(x); },
      DesignResets(p, [&](int i) { return defaults[i]; }));
}

void ReadValue(const Reader& r, const Pointer& p, DesignBounds& b, const Limits&) {
  r.Object(p, DesignKeys());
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
}

// Informational link texts: any of the variables, each optional.
void ReadValue(const Reader& r, const Pointer& p,
               std::array<std::string, kNumDesignVariables>& links, const Limits&) {
  r.Object(p, {}, DesignKeys());
  for (int i = 0; i < kNumDesignVariables; ++i) {
    const std::string name(DesignTable()[i].name);
    if (r.Has(p, name)) links[static_cast<std::size_t>(i)] = r.String(p / name);
  }
}

void ReadValue(const Reader& r, const Pointer& p, std::optional<std::string>& spec_file,
               const Limits&) {
  if (r.At(p).is_null()) {
    spec_file.reset();
    return;
  }
  const std::string path = r.String(p);
  if (path.empty()) r.Fail(p, "must be a file path or null (the built-in spec only), not empty");
  if (path.find('\0') != std::string::npos) r.Fail(p, "a file path cannot contain a NUL character");
  spec_file = path;
}

// {"roll quickness": g, ...}: the file's order is the record's. An id this build does not evaluate
// (a file from a build with more constraints) is kept, with one warning per document.
void ReadValue(const Reader& r, const Pointer& p, std::vector<ConstraintSample>& g, const Limits&) {
  const Json& values = r.At(p);
  if (!values.is_object()) {
    r.Fail(p, fmt::format("must be an object of constraint values by constraint name, not {}",
                          JsonTypeName(values)));
  }
  if (values.size() > kMaxConstraintValues) {
    r.Fail(p, fmt::format("has {} values, more than the {} a record can hold", values.size(),
                          kMaxConstraintValues));
  }
  g.clear();
  for (const std::string& id : r.KeysInOrder(p)) {
    const Pointer vp = p / id;
    if (std::any_of(g.begin(), g.end(), [&](const ConstraintSample& c) { return c.id == id; }))
      r.Fail(vp, fmt::format("the constraint \"{}\" appears more than once", id));
    if (id.empty()) r.Fail(vp, "a constraint name cannot be empty");
    g.push_back({id, r.Number(vp, kMaxResultMagnitude)});
    const auto& known = StandardConstraintNames();
    if (std::find(known.begin(), known.end(), id) == known.end()) {
      r.WarnOnce("constraint " + id, vp,
                 fmt::format("\"{}\" is not a constraint this rotorhq evaluates; its values are "
                             "kept and saved again",
                             id));
    }
  }
}

void ReadValue(const Reader& r, const Pointer& p, std::vector<GradientFallback>& f, const Limits&) {
  const Json& list = r.At(p);
  if (!list.is_array()) {
    r.Fail(p, fmt::format("must be an array of gradient fallbacks, not {}", JsonTypeName(list)));
  }
  if (list.size() > kMaxFallbacks) {
    r.Fail(p, fmt::format("has {} entries, more than the {} a record can hold", list.size(),
                          kMaxFallbacks));
  }
  f.assign(list.size(), {});
  for (std::size_t i = 0; i < list.size(); ++i) ReadObject(r, p / i, f[i]);
}

void ReadValue(const Reader& r, const Pointer& p, std::vector<IterationRecord>& h, const Limits&) {
  const Json& list = r.At(p);
  if (!list.is_array())
    r.Fail(p, fmt::format("must be an array of records, not {}", JsonTypeName(list)));
  h.assign(list.size(), {});
  for (std::size_t i = 0; i < list.size(); ++i) ReadObject(r, p / i, h[i]);
}

// Classes by constraint id: {"yaw bandwidth": "hard", ...}; every id one this rotorhq evaluates.
void ReadValue(const Reader& r, const Pointer& p, ConstraintClasses& classes, const Limits&) {
  const Json& object = r.At(p);
  if (!object.is_object()) {
    r.Fail(p, fmt::format("must be an object of constraint classes, not {}", JsonTypeName(object)));
  }
  classes.clear();
  const auto& known = StandardConstraintNames();
  for (const std::string& id : r.KeysInOrder(p)) {
    const Pointer vp = p / id;
    if (std::find(known.begin(), known.end(), id) == known.end()) {
      r.Fail(vp, fmt::format("\"{}\" is not a constraint this rotorhq evaluates", id));
    }
    const std::string name = r.String(vp);
    const auto c = ParseConstraintClass(name);
    if (!c) {
      r.Fail(vp, fmt::format(
                     "unknown class \"{}\" (expected one of: hard, soft, objective, check-only)",
                     name));
    }
    classes[id] = *c;
  }
}

// Switched-off constraints: ["heave response", ...]; every id one this rotorhq evaluates, once.
void ReadValue(const Reader& r, const Pointer& p, std::set<std::string, std::less<>>& ids,
               const Limits&) {
  const Json& list = r.At(p);
  if (!list.is_array()) {
    r.Fail(p, fmt::format("must be an array of constraint ids, not {}", JsonTypeName(list)));
  }
  ids.clear();
  const auto& known = StandardConstraintNames();
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string id = r.String(p / i);
    if (std::find(known.begin(), known.end(), id) == known.end()) {
      r.Fail(p / i, fmt::format("\"{}\" is not a constraint this rotorhq evaluates", id));
    }
    if (!ids.insert(id).second) r.Fail(p / i, fmt::format("\"{}\" is listed twice", id));
  }
}

void ReadValue(const Reader& r, const Pointer& p, Json& view, const Limits&) {
  const Json& v = r.At(p);
  if (!v.is_object()) {
    r.Fail(p,
           fmt::format("must be an object (the workbench's view state), not {}", JsonTypeName(v)));
  }
  view = v;
}

// The studies (README "Trade studies"): the keys each kind has; ValidateStudy's checks in
// Check(Session), which knows the bounds.
void ReadValue(const Reader& r, const Pointer& p, std::vector<SessionStudy>& studies,
               const Limits&) {
  const Json& list = r.At(p);
  if (!list.is_array()) {
    r.Fail(p, fmt::format("must be an array of studies, not {}", JsonTypeName(list)));
  }
  if (list.size() > 1000) r.Fail(p, "has more than 1000 studies");
  studies.assign(list.size(), {});
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Pointer at = p / i;
    if (!r.At(at).is_object()) {
      r.Fail(at, fmt::format("must be an object (a study), not {}", JsonTypeName(r.At(at))));
    }
    StudySpec& spec = studies[i].spec;
    const std::string kind = r.Has(at, "kind") ? r.String(at / "kind") : "";
    const auto k = ParseStudyKind(kind);
    if (!k) {
      r.Fail(r.Has(at, "kind") ? at / "kind" : at,
             fmt::format("{} (expected one of: grid, lhs, montecarlo, multistart)",
                         r.Has(at, "kind") ? fmt::format("unknown kind \"{}\"", kind)
                                           : std::string("the required key \"kind\" is missing")));
    }
    spec.kind = *k;
    std::vector<std::string_view> required = {"name", "kind", "csv"};
    std::vector<std::string_view> optional = {"summary"};
    required.push_back(spec.kind == StudyKind::kMonteCarlo ? "parameters" : "variables");
    if (spec.kind != StudyKind::kGrid) {
      required.push_back("points");
      optional.push_back("seed");
    }
    if (spec.kind == StudyKind::kMultistart) optional.push_back("max_iterations");
    r.Object(at, required, optional);
    spec.name = r.String(at / "name");
    spec.csv = r.String(at / "csv");
    if (spec.kind != StudyKind::kGrid) {
      spec.points = static_cast<int>(r.Integer(at / "points", 1, kMaxStudyPoints));
      if (r.Has(at, "seed")) {
        spec.seed = static_cast<std::uint64_t>(r.Integer(at / "seed", 0, (1LL << 53)));
      }
    }
    if (r.Has(at, "max_iterations")) {
      spec.max_iterations = static_cast<int>(r.Integer(at / "max_iterations", 1, 1000));
    }
    const char* items = spec.kind == StudyKind::kMonteCarlo ? "parameters" : "variables";
    const Json& entries = r.At(at / items);
    if (!entries.is_array()) {
      r.Fail(at / items, fmt::format("must be an array, not {}", JsonTypeName(entries)));
    }
    for (std::size_t j = 0; j < entries.size(); ++j) {
      const Pointer e = at / items / j;
      if (spec.kind != StudyKind::kMonteCarlo) {
        const bool grid = spec.kind == StudyKind::kGrid;
        r.Object(e, grid ? std::vector<std::string_view>{"name", "lower", "upper", "count"}
                         : std::vector<std::string_view>{"name", "lower", "upper"});
        StudyVariable v;
        v.name = r.String(e / "name");
        v.lower = r.Number(e / "lower", kMaxParameterMagnitude);
        v.upper = r.Number(e / "upper", kMaxParameterMagnitude);
        if (grid) v.count = static_cast<int>(r.Integer(e / "count", 2, 10000));
        spec.variables.push_back(v);
        continue;
      }
      if (!r.At(e).is_object()) r.Fail(e, "must be an object (a parameter and its distribution)");
      const std::string dist = r.Has(e, "distribution") ? r.String(e / "distribution") : "";
      const auto d = ParseDistribution(dist);
      if (!d) {
        r.Fail(r.Has(e, "distribution") ? e / "distribution" : e,
               fmt::format("{} (expected normal, with mean and sd, or uniform, with lower and upper)",
                           r.Has(e, "distribution")
                               ? fmt::format("unknown distribution \"{}\"", dist)
                               : std::string("the required key \"distribution\" is missing")));
      }
      const bool normal = *d == Distribution::kNormal;
      const char* ka = normal ? "mean" : "lower";
      const char* kb = normal ? "sd" : "upper";
      r.Object(e, {"name", "distribution", ka, kb});
      StudyParameter q;
      q.name = r.String(e / "name");
      q.distribution = *d;
      q.a = r.Number(e / ka, kMaxParameterMagnitude);
      q.b = r.Number(e / kb, kMaxParameterMagnitude);
      spec.parameters.push_back(q);
    }
    if (r.Has(at, "summary")) {
      const Json& summary = r.At(at / "summary");
      if (!summary.is_object()) {
        r.Fail(at / "summary", fmt::format("must be an object (what the study's last run found), "
                                           "not {}",
                                           JsonTypeName(summary)));
      }
      studies[i].summary = summary;
    }
  }
}

// A state's problem settings (present only in state lines that carry them).
void ReadValue(const Reader& r, const Pointer& p, std::optional<ProblemSettings>& problem,
               const Limits&) {
  ProblemSettings settings;
  ReadObject(r, p, settings);
  problem = std::move(settings);
}

void Check(const Reader& r, const Pointer& p, const Aircraft& a) {
  CheckWith<Aircraft>(
      r, p, a, [](const Aircraft& x) { ValidateAircraft(x); }, LeafResets(p, Aircraft{}));
}

template <class S>
void CheckSettings(const Reader& r, const Pointer& p, const S& s) {
  CheckWith<S>(
      r, p, s, [](const S& x) { x.Validate(); }, LeafResets(p, S{}));
}

void Check(const Reader& r, const Pointer& p, const ManeuverSettings& s) { CheckSettings(r, p, s); }
void Check(const Reader& r, const Pointer& p, const ObjectiveSettings& s) {
  CheckSettings(r, p, s);
}
void Check(const Reader& r, const Pointer& p, const ConstraintSettings& s) {
  CheckSettings(r, p, s);
}
void Check(const Reader& r, const Pointer& p, const OptimizerSettings& s) {
  CheckSettings(r, p, s);
}

// What needs more than one member: the design within the bounds, the charts of the problem in the
// built-in spec (with a custom spec file, ResolveCharts checks them).
void Check(const Reader& r, const Pointer& p, const Session& s) {
  const DesignBounds bounds = s.bounds;
  CheckWith<Design>(
      r, p / "design", s.design, [bounds](const Design& d) { ValidateDesign(d, bounds); },
      DesignResets(p / "design", [&](int i) {
        const auto k = static_cast<std::size_t>(i);
        return 0.5 * (bounds.lower[k] + bounds.upper[k]);
      }));
  for (std::size_t i = 0; i < s.studies.size(); ++i) {
    const Pointer at = p / "studies" / i;
    for (std::size_t j = 0; j < i; ++j) {
      if (s.studies[j].spec.name == s.studies[i].spec.name) {
        r.Fail(at / "name", fmt::format("the study name \"{}\" is used twice", s.studies[i].spec.name));
      }
    }
    try {
      ValidateStudy(s.studies[i].spec, nullptr);  // its form; the bounds when it is run
    } catch (const std::invalid_argument& e) {
      // "variables[1].count: must be ..." names a place within the study: point at it.
      const std::string message = e.what();
      const auto colon = message.find(": ");
      Pointer place = at;
      if (colon != std::string::npos) {
        std::string token;
        for (char ch : message.substr(0, colon) + ".") {
          if (ch == '.' || ch == '[' || ch == ']') {
            if (!token.empty()) place /= token;
            token.clear();
          } else {
            token += ch;
          }
        }
      }
      const bool found = colon != std::string::npos && r.At(Pointer()).contains(place);
      r.Fail(found ? place : at, found ? message.substr(colon + 2) : message);
    }
  }
  if (!s.spec_file) {
    if (const auto problem =
            ChartProblem(s.problem.constraints, BuiltInCharts(), "the built-in specification")) {
      r.Fail(p / "problem" / "constraints" / problem->setting, problem->problem);
    }
  }
}

}  // namespace

Session ReadSession(const Reader& r) {
  Session s;
  ReadObject(r, Pointer(), s, {"format", "version"});
  return s;
}

IterationRecord ReadRecord(const Reader& r, const Pointer& p) {
  IterationRecord rec;
  ReadObject(r, p, rec);
  return rec;
}

SessionState ReadState(const Reader& r, const Pointer& p) {
  SessionState st;
  ReadObject(r, p, st);
  return st;
}

}  // namespace rotorhq::sessions::detail

namespace rotorhq::sessions {

using detail::Json;
using detail::Pointer;
using detail::Reader;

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
  Json root = doc.root();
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
  const Json& version = root["version"];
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
                       "{}); open it with a newer rotorhq",
                       version.dump(), kOldestSessionVersion, kSessionVersion));
  }
  const long long v = version.get<long long>();
  if (v < kOldestSessionVersion) {
    r.Fail(Pointer("/version"),
           fmt::format("version {} is not a session version (this rotorhq reads versions {} to {})",
                       v, kOldestSessionVersion, kSessionVersion));
  }
  out.file_version = static_cast<int>(v);
  detail::Upgrade(r, root, out.file_version);
  out.session = detail::ReadSession(r);
  r.FinishWarnings();
  return out;
}

IterationRecord RecordFromJson(const JsonDocument& doc, const nlohmann::json::json_pointer& pointer,
                               double a_r_before_version_4) {
  // A journal line of an earlier release holds its constraint values as a version-2 array, or a
  // design without a_r.
  Json root = doc.root();
  Reader r(doc, root, nullptr);
  if (root.contains(pointer) && root.at(pointer).is_object()) {
    detail::UpgradeRecordConstraints(r, root, pointer / "constraints");
    detail::UpgradeDesignBeforeVersion4(root, pointer / "design", a_r_before_version_4);
  }
  return detail::ReadRecord(r, pointer);
}

SessionState StateFromJson(const JsonDocument& doc, const nlohmann::json::json_pointer& pointer,
                           double a_r_before_version_4) {
  Json root = doc.root();
  const Reader r(doc, root, nullptr);
  if (root.contains(pointer) && root.at(pointer).is_object()) {
    detail::UpgradeDesignBeforeVersion4(root, pointer / "design", a_r_before_version_4);
  }
  return detail::ReadState(r, pointer);
}

}  // namespace rotorhq::sessions
