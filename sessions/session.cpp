// The session value: presets, default links, the state part, and equality (every member the
// descriptions of session_schema.hpp list, doubles compared bit for bit).
#include "sessions/session.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <stdexcept>

#include "sessions/session_schema.hpp"

namespace rotorhq::sessions {
namespace {

bool SameDouble(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

template <class T>
bool Same(const T& a, const T& b) {
  return a == b;
}
bool Same(double a, double b) { return SameDouble(a, b); }
bool Same(const Design& a, const Design& b) {
  for (int i = 0; i < kNumDesignVariables; ++i) {
    if (!SameDouble(a[i], b[i])) return false;
  }
  return true;
}
bool Same(const DesignBounds& a, const DesignBounds& b) {
  for (std::size_t k = 0; k < a.lower.size(); ++k) {
    if (!SameDouble(a.lower[k], b.lower[k]) || !SameDouble(a.upper[k], b.upper[k])) return false;
  }
  return true;
}
bool Same(const std::vector<ConstraintSample>& a, const std::vector<ConstraintSample>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].id != b[i].id || !SameDouble(a[i].value, b[i].value)) return false;
  }
  return true;
}
bool Same(const std::vector<IterationRecord>& a, const std::vector<IterationRecord>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!SameRecord(a[i], b[i])) return false;
  }
  return true;
}

template <class T>
bool SameAs(const void* a, const void* b) {
  return Same(*static_cast<const T*>(a), *static_cast<const T*>(b));
}

// Two structs are equal when their leaves are, pairwise.
template <class S>
bool SameMembers(const S& a, const S& b) {
  struct Leaf {
    const void* value;
    bool (*same)(const void*, const void*);
  };
  std::vector<Leaf> x;
  std::vector<const void*> y;
  schema::ForEachLeaf(a, [&](const auto&, const auto& m) {
    x.push_back({&m, &SameAs<std::remove_cvref_t<decltype(m)>>});
  });
  schema::ForEachLeaf(b, [&](const auto&, const auto& m) { y.push_back(&m); });
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!x[i].same(x[i].value, y[i])) return false;
  }
  return true;
}

}  // namespace

std::array<std::string, kNumDesignVariables> Session::DefaultLinks() {
  std::array<std::string, kNumDesignVariables> links;
  for (int i = 0; i < kNumDesignVariables; ++i)
    links[static_cast<std::size_t>(i)] = std::string(DesignTable()[i].link);
  return links;
}

bool SameRecord(const IterationRecord& a, const IterationRecord& b) { return SameMembers(a, b); }

bool operator==(const Session& a, const Session& b) { return SameMembers(a, b); }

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

SessionState StateOf(const Session& session) {
  return {session.design, session.optimizer, session.view, session.problem};
}

}  // namespace rotorhq::sessions
