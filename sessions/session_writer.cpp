// Writing session documents: one archive that writes any described struct (session_schema.hpp),
// and the check that nothing is written that would not read back.
#include <fmt/format.h>

#include <cmath>

#include "sessions/session_reader.hpp"
#include "sessions/session_schema.hpp"

namespace rotorhq::sessions {
namespace {

using detail::Json;
using detail::Pointer;
using detail::WithoutFinalPeriod;
using OrderedJson = nlohmann::ordered_json;

[[noreturn]] void ThrowUnserializable(const std::string& path, const std::string& problem) {
  throw SessionError(
      fmt::format("The session cannot be written: {} {}.", path, WithoutFinalPeriod(problem)), path,
      WithoutFinalPeriod(problem));
}

// The values of the document, one overload per member type.
OrderedJson ToJson(double v) { return v; }
OrderedJson ToJson(int v) { return v; }
OrderedJson ToJson(bool v) { return v; }
OrderedJson ToJson(const std::string& v) { return v; }
OrderedJson ToJson(Algorithm v) { return ToString(v); }
OrderedJson ToJson(GradientMethod v) { return ToString(v); }
OrderedJson ToJson(FitWeighting v) { return ToString(v); }
OrderedJson ToJson(EffortGradient v) { return ToString(v); }
OrderedJson ToJson(const Json& view) { return OrderedJson(view); }

OrderedJson ToJson(const std::array<bool, kNumDesignVariables>& frozen) {
  OrderedJson names = OrderedJson::array();
  for (int i = 0; i < kNumDesignVariables; ++i) {
    if (frozen[static_cast<std::size_t>(i)]) names.push_back(DesignTable()[i].name);
  }
  return names;
}

OrderedJson ToJson(const Design& d) {
  OrderedJson j = OrderedJson::object();
  for (int i = 0; i < kNumDesignVariables; ++i) j[std::string(DesignTable()[i].name)] = d[i];
  return j;
}

OrderedJson ToJson(const DesignBounds& b) {
  OrderedJson j = OrderedJson::object();
  for (int i = 0; i < kNumDesignVariables; ++i) {
    const auto k = static_cast<std::size_t>(i);
    j[std::string(DesignTable()[i].name)] =
        OrderedJson{{"lower", b.lower[k]}, {"upper", b.upper[k]}};
  }
  return j;
}

OrderedJson ToJson(const std::array<std::string, kNumDesignVariables>& links) {
  OrderedJson j = OrderedJson::object();
  for (int i = 0; i < kNumDesignVariables; ++i)
    j[std::string(DesignTable()[i].name)] = links[static_cast<std::size_t>(i)];
  return j;
}

OrderedJson ToJson(const std::optional<std::string>& path) {
  return path ? OrderedJson(*path) : OrderedJson(nullptr);
}

OrderedJson ToJson(const ConstraintClasses& classes) {
  OrderedJson j = OrderedJson::object();
  for (const auto& [id, c] : classes) j[id] = std::string(ToString(c));
  return j;
}

OrderedJson ToJson(const std::set<std::string, std::less<>>& ids) {
  OrderedJson j = OrderedJson::array();
  for (const std::string& id : ids) j.push_back(id);
  return j;
}

OrderedJson ToJson(const std::vector<ConstraintSample>& g) {
  OrderedJson j = OrderedJson::object();
  for (const ConstraintSample& c : g) {
    if (j.contains(c.id)) {
      ThrowUnserializable("", fmt::format("has the constraint \"{}\" twice", c.id));
    }
    j[c.id] = c.value;
  }
  return j;
}

// The studies: kind-specific keys (a grid's counts, a Monte Carlo parameter's mean and sd or
// lower and upper), hence by hand rather than by a description.
OrderedJson ToJson(const std::vector<SessionStudy>& studies) {
  OrderedJson list = OrderedJson::array();
  for (std::size_t i = 0; i < studies.size(); ++i) {
    const StudySpec& spec = studies[i].spec;
    OrderedJson j = OrderedJson::object();
    j["name"] = spec.name;
    j["kind"] = std::string(ToString(spec.kind));
    if (spec.kind != StudyKind::kMonteCarlo) {
      j["variables"] = OrderedJson::array();
      for (const StudyVariable& v : spec.variables) {
        OrderedJson vj = {{"name", v.name}, {"lower", v.lower}, {"upper", v.upper}};
        if (spec.kind == StudyKind::kGrid) vj["count"] = v.count;
        j["variables"].push_back(vj);
      }
    } else {
      j["parameters"] = OrderedJson::array();
      for (const StudyParameter& q : spec.parameters) {
        const bool normal = q.distribution == Distribution::kNormal;
        j["parameters"].push_back(OrderedJson{{"name", q.name},
                                              {"distribution", std::string(ToString(q.distribution))},
                                              {normal ? "mean" : "lower", q.a},
                                              {normal ? "sd" : "upper", q.b}});
      }
    }
    if (spec.kind != StudyKind::kGrid) {
      j["points"] = spec.points;
      j["seed"] = spec.seed;
    }
    if (spec.kind == StudyKind::kMultistart) j["max_iterations"] = spec.max_iterations;
    j["csv"] = spec.csv;
    if (!studies[i].summary.empty()) j["summary"] = OrderedJson(studies[i].summary);
    list.push_back(std::move(j));
  }
  return list;
}

template <class S>
OrderedJson Write(const S& s);

// A value's problem found while writing it, thrown again with `prefix` (a key or "[i]") in front
// of its JSON path, so that the message names the place in the whole document.
template <class F>
auto Within(const std::string& prefix, F write) {
  try {
    return write();
  } catch (const SessionError& e) {
    const std::string& inner = e.json_path;
    ThrowUnserializable(inner.empty() || inner == "(root)" ? prefix
                        : inner.front() == '['             ? prefix + inner
                                                           : prefix + "." + inner,
                        e.problem);
  }
}

template <class S>
OrderedJson ToJson(const std::vector<S>& list) {
  OrderedJson j = OrderedJson::array();
  for (std::size_t i = 0; i < list.size(); ++i)
    j.push_back(Within(fmt::format("[{}]", i), [&] { return Write(list[i]); }));
  return j;
}

// A state's problem settings, in the layout of the session's "problem".
OrderedJson ToJson(const std::optional<ProblemSettings>& problem) { return Write(*problem); }

// Optional values are written always, except a list that is empty and a state's absent problem
// (spec_file is written as null when absent: that null is its documented value).
template <class T>
bool Omitted(const T&) {
  return false;
}
template <class S>
bool Omitted(const std::vector<S>& list) {
  return list.empty();
}
bool Omitted(const ConstraintClasses& classes) { return classes.empty(); }
bool Omitted(const std::set<std::string, std::less<>>& ids) { return ids.empty(); }
bool Omitted(const std::optional<ProblemSettings>& problem) { return !problem.has_value(); }

class WriteArchive {
 public:
  explicit WriteArchive(OrderedJson j = OrderedJson::object()) : j_(std::move(j)) {}
  template <class T, class... L>
  void Field(std::string_view key, const T& v, L...) {
    j_[std::string(key)] = Within(std::string(key), [&] { return ToJson(v); });
  }
  template <class T, class... L>
  void Optional(std::string_view key, const T& v, L...) {
    if (!Omitted(v)) Field(key, v);
  }
  void Optional(std::string_view key, const double& v, const schema::Limits&,
                schema::OmitWhen omit) {
    if (v != omit.value) Field(key, v);
  }
  template <class S>
  void Object(std::string_view key, const S& s) {
    j_[std::string(key)] = Within(std::string(key), [&] { return Write(s); });
  }
  OrderedJson Take() { return std::move(j_); }

 private:
  OrderedJson j_;
};

template <class S>
OrderedJson Write(const S& s) {
  WriteArchive a;
  schema::Describe(a, s);
  return a.Take();
}

OrderedJson ToJson(const Session& s) {
  WriteArchive a(OrderedJson{{"format", kSessionFormat}, {"version", kSessionVersion}});
  schema::Describe(a, s);
  return a.Take();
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

void CheckWritable(const OrderedJson& j) {
  if (auto bad = Unwritable(j, Pointer(), 0))
    ThrowUnserializable(JsonDocument::PathOf(bad->first), bad->second);
}

// Reads `j` (written for `what`: "record", "state") back with `read`, with the checks of a session
// file; returns what was read.
template <class F>
auto ReadBack(const OrderedJson& j, const std::string& what, F read) {
  CheckWritable(j);
  const std::string text = j.dump();
  const JsonDocument doc(text, what);
  const detail::Reader r(doc, doc.root(), nullptr);
  try {
    return read(r);
  } catch (const SessionError& e) {
    ThrowUnserializable(e.json_path == "(root)" ? "the " + what : what + " " + e.json_path,
                        e.problem);
  }
}

}  // namespace

nlohmann::ordered_json RecordToJson(const IterationRecord& record) {
  OrderedJson j = Write(record);
  // The journal writes these: they must read back (the same checks as a history entry).
  const IterationRecord back = ReadBack(
      j, "record", [](const detail::Reader& r) { return detail::ReadRecord(r, Pointer()); });
  if (!SameRecord(back, record)) {
    ThrowUnserializable("the record", "does not read back as the same record");
  }
  return j;
}

nlohmann::ordered_json StateToJson(const SessionState& state) {
  SessionState written = state;
  if (!written.view.is_object()) written.view = Json::object();
  OrderedJson j = Write(written);
  (void)ReadBack(j, "state",
                 [](const detail::Reader& r) { return detail::ReadState(r, Pointer()); });
  return j;
}

std::string SerializeSession(const Session& session) {
  const OrderedJson j = ToJson(session);
  CheckWritable(j);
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

}  // namespace rotorhq::sessions
