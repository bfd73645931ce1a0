#include "ui/model/study_table.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include "sessions/safe_file.hpp"
#include "sessions/study_file.hpp"

namespace rotorhq::ui {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Number(const std::string& s) {
  if (s.empty()) return kNaN;
  try {
    return std::stod(s);
  } catch (const std::exception&) {
    return kNaN;
  }
}

std::string Label(const std::string& name) {
  if (const auto i = FindDesignVariable(name)) {
    return fmt::format("{} ({})", name, DesignTable()[*i].unit);
  }
  if (const UncertainQuantity* q = FindUncertainQuantity(name)) {
    return fmt::format("{} ({})", name, q->unit);
  }
  return name;
}

}  // namespace

StudyTable LoadStudyTable(const std::string& csv_path, const StudySpec* spec) {
  StudyTable t;
  sessions::StudyCsvRows rows;
  try {
    if (!std::filesystem::exists(csv_path)) {
      t.error = fmt::format("no rows yet: {} does not exist (r runs the study)", csv_path);
      return t;
    }
    rows = sessions::ReadStudyCsv(csv_path);
  } catch (const std::exception& e) {
    t.error = e.what();
    return t;
  }
  const auto header = SplitCsvLine(rows.header);
  if (!header || header->empty() || (*header)[0] != "index") {
    t.error = fmt::format("{} is not a study CSV (its first line is not a study's header)", csv_path);
    return t;
  }
  std::map<std::string, std::size_t> col;
  std::size_t status_col = 0;
  for (std::size_t i = 0; i < header->size(); ++i) {
    const std::string& h = (*header)[i];
    col[h] = i;
    if (h == "status") status_col = i;
    if (h.rfind("g:", 0) == 0) t.constraints.push_back(h.substr(2));
  }
  for (std::size_t i = 1; i < status_col; ++i) t.inputs.push_back((*header)[i]);
  if (spec && t.inputs != StudyInputNames(*spec)) {
    t.error = fmt::format("{} is not this study's CSV (its inputs are not the study's)", csv_path);
    return t;
  }
  for (const std::string& line : rows.lines) {
    const auto f = SplitCsvLine(line);
    if (!f || f->size() != header->size()) continue;
    std::vector<double> x;
    for (std::size_t i = 1; i < status_col; ++i) x.push_back(Number((*f)[i]));
    std::vector<double> g;
    std::vector<int> level;
    for (const std::string& c : t.constraints) {
      g.push_back(Number((*f)[col["g:" + c]]));
      const double l = col.count("level:" + c) ? Number((*f)[col["level:" + c]]) : kNaN;
      level.push_back(std::isfinite(l) ? static_cast<int>(l) : 0);
    }
    t.index.push_back(static_cast<long long>(Number((*f)[0])));
    t.x.push_back(std::move(x));
    t.g.push_back(std::move(g));
    t.level.push_back(std::move(level));
    t.objective.push_back(Number((*f)[col["objective"]]));
    t.status.push_back((*f)[status_col]);
  }
  if (t.x.empty()) t.error = fmt::format("no rows yet in {} (r runs the study)", csv_path);
  // What the rows say (counts, ranking), from the rows themselves: a session's summary may be
  // older than its CSV (a run stopped by a signal).
  if (spec && t.error.empty()) t.summary = sessions::StudySummary(*spec, StudyPointCount(*spec), rows, {});
  return t;
}

std::string StudyCsvPath(const sessions::SessionStudy& study, const std::string& session_path) {
  const std::filesystem::path p(study.spec.csv);
  if (p.is_absolute() || session_path.empty()) return study.spec.csv;
  return (std::filesystem::path(sessions::FolderOf(session_path)) / p).string();
}

StudyView MakeStudyView(const StudyTable& t, const sessions::SessionStudy& study, int index,
                        int count, int constraint, const Design& current) {
  StudyView v;
  v.visible = true;
  const StudySpec& spec = study.spec;
  std::string inputs;
  for (const std::string& n : StudyInputNames(spec)) inputs += (inputs.empty() ? "" : " x ") + n;
  v.title = fmt::format("study {}/{} \"{}\": {} {}, {} points", index + 1, count, spec.name,
                        ToString(spec.kind), inputs, StudyPointCount(spec));
  if (!t.error.empty()) {
    v.empty_note = t.error;
    return v;
  }
  const bool objective = constraint < 0 || constraint >= static_cast<int>(t.constraints.size());
  v.quantity = objective ? std::string("objective J + objective terms (deg² s), shaded low to high")
                         : fmt::format("g of {} (g <= 0 meets it; chart constraints coloured by "
                                       "their Level)",
                                       t.constraints[static_cast<std::size_t>(constraint)]);
  auto value = [&](std::size_t r) {
    return objective ? t.objective[r] : t.g[r][static_cast<std::size_t>(constraint)];
  };
  auto level = [&](std::size_t r) {
    return objective ? 0 : t.level[r][static_cast<std::size_t>(constraint)];
  };
  int failed = 0, known = 0, violated = 0, beyond = 0;
  for (std::size_t r = 0; r < t.x.size(); ++r) {
    failed += !std::isfinite(t.objective[r]);  // not evaluated (its status says why)
    const double g = value(r);
    if (std::isfinite(g)) {
      ++known;
      violated += g > 0;
    }
    beyond += level(r) > 1;
  }
  const double n = static_cast<double>(t.x.size());
  v.lines.push_back(fmt::format("{} of {} points in the CSV", t.x.size(), StudyPointCount(spec)));
  if (failed) v.lines.push_back(fmt::format("{} could not be evaluated", failed));
  if (!objective) {
    v.lines.push_back(fmt::format("violated at {} ({:.1f} %)", violated, 100.0 * violated / n));
    if (beyond) v.lines.push_back(fmt::format("beyond Level 1 at {} ({:.1f} %)", beyond, 100.0 * beyond / n));
  }
  if (spec.kind == StudyKind::kMonteCarlo) {
    v.histogram = true;
    for (std::size_t r = 0; r < t.x.size(); ++r) {
      if (std::isfinite(value(r))) v.values.push_back(value(r));
    }
    // The run's own statistics of this constraint (over the points where it is known / graded).
    const std::string id = objective ? "" : t.constraints[static_cast<std::size_t>(constraint)];
    const nlohmann::json* c = nullptr;
    if (!objective && t.summary.is_object() && t.summary.contains("constraints") &&
        t.summary["constraints"].contains(id))
      c = &t.summary["constraints"][id];
    if (c && c->contains("violated_fraction")) {
      std::string ci;
      if (c->contains("violated_ci95") && (*c)["violated_ci95"].size() == 2)
        ci = fmt::format(" (95 %: {:.3f}-{:.3f})", (*c)["violated_ci95"][0].get<double>(),
                         (*c)["violated_ci95"][1].get<double>());
      v.lines.push_back(fmt::format("P(violated) = {:.3f}{} over {} known", (*c)["violated_fraction"].get<double>(),
                                    ci, (*c).value("known", 0)));
    }
    if (c && c->contains("beyond_level1_fraction"))
      v.lines.push_back(fmt::format("P(beyond Level 1) = {:.3f}", (*c)["beyond_level1_fraction"].get<double>()));
    if (c && c->contains("mean"))
      v.lines.push_back(fmt::format("g: mean {:.4g}, sd {:.3g}, 5-95 % {:.4g} to {:.4g}",
                                    (*c)["mean"].get<double>(), (*c)["sd"].get<double>(),
                                    (*c)["p05"].get<double>(), (*c)["p95"].get<double>()));
  } else if (!t.inputs.empty()) {
    v.map = true;
    const int ix = 0, iy = t.inputs.size() > 1 ? 1 : 0;
    v.x_label = Label(t.inputs[ix]);
    v.y_label = t.inputs.size() > 1 ? Label(t.inputs[iy]) : "(one input)";
    if (spec.kind == StudyKind::kGrid && spec.variables.size() == 2) {
      v.nx = spec.variables[0].count;
      v.ny = spec.variables[1].count;
    }
    if (spec.variables.size() > 2) {
      v.lines.push_back(fmt::format("the map shows {} and {}; the other inputs are projected",
                                    t.inputs[0], t.inputs[1]));
    }
    const auto& vars = spec.variables;
    v.x0 = vars[0].lower;
    v.x1 = vars[0].upper;
    v.y0 = vars.size() > 1 ? vars[1].lower : 0.0;
    v.y1 = vars.size() > 1 ? vars[1].upper : 1.0;
    // A grid's cells by their point's index (rows of a run not finished are in the order they
    // came); a hypercube's points as they are.
    if (v.nx > 0) v.points.assign(static_cast<std::size_t>(v.nx * v.ny), {0, 0, kNaN, 0});
    for (std::size_t r = 0; r < t.x.size(); ++r) {
      const StudyMapPoint p{t.x[r][ix], vars.size() > 1 ? t.x[r][iy] : 0.5, value(r), level(r)};
      if (v.nx > 0 && t.index[r] >= 0 && t.index[r] < v.nx * v.ny) {
        v.points[static_cast<std::size_t>(t.index[r])] = p;
      } else if (v.nx == 0) {
        v.points.push_back(p);
      }
    }
    v.objective = objective;
    const auto xi = FindDesignVariable(vars[0].name);
    const auto yi = vars.size() > 1 ? FindDesignVariable(vars[1].name) : std::nullopt;
    if (xi && yi) {
      const double cx = current[*xi], cy = current[*yi];
      if (cx >= v.x0 && cx <= v.x1 && cy >= v.y0 && cy <= v.y1) v.current = std::pair{cx, cy};
    }
  }
  const nlohmann::json& summary = t.summary.is_object() ? t.summary : study.summary;
  if (summary.is_object() && summary.contains("sensitivity") && summary["sensitivity"].is_object()) {
    const std::string key =
        objective ? "objective" : "g:" + t.constraints[static_cast<std::size_t>(constraint)];
    const nlohmann::json& ranked = summary["sensitivity"].value(key, nlohmann::json::array());
    for (const auto& e : ranked) {
      if (!e.is_object() || !e.contains("input") || !e["input"].is_string() ||
          !e.contains("coefficient") || !e["coefficient"].is_number())
        continue;  // a hand-edited summary: skipped, never a crash
      v.ranking.emplace_back(e["input"].get<std::string>(), e["coefficient"].get<double>());
    }
  }
  v.lines.push_back("rows: " + spec.csv);
  return v;
}

}  // namespace rotorhq::ui
