#include "sessions/study_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>

#include "sessions/safe_file.hpp"

namespace rotorhq::sessions {

namespace {

double Now() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

long long IndexOf(const std::string& line) {
  const auto comma = line.find(',');
  return std::stoll(line.substr(0, comma));
}

std::optional<double> NumberOf(const std::string& field) {
  if (field.empty()) return std::nullopt;
  try {
    std::size_t used = 0;
    const double v = std::stod(field, &used);
    if (used != field.size() || !std::isfinite(v)) return std::nullopt;
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

StudyCsvRows ReadStudyCsv(const std::string& path) {
  const std::string text = ReadWholeFile(path, "study CSV");
  StudyCsvRows rows;
  std::size_t start = 0;
  bool first = true;
  while (start < text.size()) {
    const auto end = text.find('\n', start);
    if (end == std::string::npos) {  // no newline: a row cut short by a kill
      rows.torn_last_line = true;
      break;
    }
    std::string line = text.substr(start, end - start);
    start = end + 1;
    if (first) {
      rows.header = std::move(line);
      first = false;
    } else if (!line.empty()) {
      rows.lines.push_back(std::move(line));
    }
  }
  return rows;
}

StudyCsvWriter::StudyCsvWriter(std::string path, std::string header, const StudyPlan& plan,
                               StudyCsvMode mode)
    : path_(std::move(path)), header_(std::move(header)) {
  // The advisory lock: a second run writing the same file would interleave rows.
  const std::string lock_path = path_ + ".lock";
  lock_fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (lock_fd_ < 0) {
    throw FileError(fmt::format("Cannot create the study CSV '{}': {}.", path_, std::strerror(errno)));
  }
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw FileError(fmt::format(
        "The study CSV '{}' is being written by another rotorhq study (it holds '{}').", path_,
        lock_path));
  }
  try {
    Load(plan, mode);
  } catch (...) {
    // A constructor that throws has no destructor run: give the lock back here.
    if (fd_ >= 0) ::close(fd_);
    ::close(lock_fd_);
    throw;
  }
}

void StudyCsvWriter::Load(const StudyPlan& plan, StudyCsvMode mode) {
  const bool exists = ::access(path_.c_str(), F_OK) == 0;
  StudyCsvRows old;
  if (exists) old = ReadStudyCsv(path_);
  const bool has_rows = !old.lines.empty() || old.torn_last_line;
  if (exists && has_rows && mode == StudyCsvMode::kNew) {
    throw FileError(fmt::format(
        "The study CSV '{}' already has {} row(s); --resume continues that run, --overwrite starts "
        "it again, or give another file with -o.",
        path_, old.lines.size()));
  }
  if (mode != StudyCsvMode::kResume || !exists || (old.header.empty() && !has_rows)) {
    OpenForAppend(true);
    return;
  }
  if (old.header != header_) {
    throw FileError(fmt::format(
        "The study CSV '{}' was written by another study (its header differs: other inputs or "
        "constraints); it was left as it is, give another file with -o or --overwrite.",
        path_));
  }
  const std::size_t num_inputs = StudyInputNames(plan.spec()).size();
  std::vector<std::string> kept;
  for (std::size_t n = 0; n < old.lines.size(); ++n) {
    const std::string& line = old.lines[n];
    const auto fields = SplitCsvLine(line);
    const std::size_t line_no = n + 2;
    long long index = -1;
    bool ok = fields && fields->size() > num_inputs;
    if (ok) {
      try {
        std::size_t used = 0;
        index = std::stoll((*fields)[0], &used);
        ok = used == (*fields)[0].size();
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok || index < 0 || index >= plan.size()) {
      throw FileError(fmt::format("The study CSV '{}' line {}: not a row of this study (its index "
                                  "is missing or outside 0..{}); it was left as it is.",
                                  path_, line_no, plan.size() - 1));
    }
    const std::vector<double> x = plan.Inputs(index);
    for (std::size_t j = 0; j < num_inputs; ++j) {
      if ((*fields)[1 + j] != FormatStudyNumber(x[j])) {
        throw FileError(fmt::format(
            "The study CSV '{}' line {}: point {}'s inputs are not the ones this study draws (the "
            "study's ranges, counts or seed changed); it was left as it is, give another file with "
            "-o or --overwrite.",
            path_, line_no, index));
      }
    }
    if (!done_.insert(index).second) {
      throw FileError(fmt::format("The study CSV '{}' line {}: point {} is there twice; it was "
                                  "left as it is.",
                                  path_, line_no, index));
    }
    kept.push_back(line);
  }
  resumed_ = kept.size();
  dropped_torn_ = old.torn_last_line;
  if (dropped_torn_) {
    // Rewrite without the torn line (atomically), then append after it.
    std::string text = header_ + "\n";
    for (const std::string& l : kept) text += l + "\n";
    WriteFileAtomically(path_, text, "study CSV", {.overwrite = true, .keep_backup = false});
  }
  OpenForAppend(false);
}

StudyCsvWriter::~StudyCsvWriter() {
  if (fd_ >= 0) {
    ::fdatasync(fd_);
    ::close(fd_);
  }
  if (lock_fd_ >= 0) {
    ::unlink((path_ + ".lock").c_str());  // while still holding it: no other run can be inside
    ::close(lock_fd_);
  }
}

void StudyCsvWriter::OpenForAppend(bool truncate) {
  const int flags = O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | (truncate ? O_TRUNC : 0);
  fd_ = ::open(path_.c_str(), flags, 0666);
  if (fd_ < 0) {
    throw FileError(fmt::format("Cannot write the study CSV '{}': {}.", path_, std::strerror(errno)));
  }
  if (truncate && !WriteAll(fd_, header_ + "\n")) {
    throw FileError(fmt::format("Cannot write the study CSV '{}': {}.", path_, std::strerror(errno)));
  }
  ::fdatasync(fd_);
  SyncDirectory(FolderOf(path_));
  last_sync_ = Now();
}

void StudyCsvWriter::Append(long long index, const std::string& line) {
  if (!WriteAll(fd_, line + "\n")) {
    throw FileError(fmt::format("Cannot write the study CSV '{}': {}; the rows written so far are "
                                "kept (--resume continues).",
                                path_, std::strerror(errno)));
  }
  done_.insert(index);
  if (Now() - last_sync_ >= 1.0) {
    ::fdatasync(fd_);
    last_sync_ = Now();
  }
}

StudyCsvRows StudyCsvWriter::Finish() {
  ::fdatasync(fd_);
  StudyCsvRows rows = ReadStudyCsv(path_);
  std::stable_sort(rows.lines.begin(), rows.lines.end(),
                   [](const std::string& a, const std::string& b) { return IndexOf(a) < IndexOf(b); });
  std::string text = header_ + "\n";
  for (const std::string& l : rows.lines) text += l + "\n";
  ::close(fd_);
  fd_ = -1;
  WriteFileAtomically(path_, text, "study CSV", {.overwrite = true, .keep_backup = false});
  return rows;
}

namespace {

// Standardized regression coefficients of y on the inputs (rows with every value known), or an
// empty object when there are too few rows or an input does not vary.
nlohmann::json Sensitivity(const std::vector<std::string>& inputs, const Eigen::MatrixXd& x,
                           const std::vector<std::optional<double>>& y) {
  std::vector<int> use;
  for (int i = 0; i < static_cast<int>(y.size()); ++i) {
    if (y[static_cast<std::size_t>(i)]) use.push_back(i);
  }
  const int m = static_cast<int>(inputs.size());
  if (static_cast<int>(use.size()) < m + 2) return nlohmann::json::array();
  Eigen::MatrixXd a(use.size(), m + 1);
  Eigen::VectorXd b(use.size());
  for (std::size_t r = 0; r < use.size(); ++r) {
    a.row(static_cast<Eigen::Index>(r)).head(m) = x.row(use[r]);
    a(static_cast<Eigen::Index>(r), m) = 1.0;
    b(static_cast<Eigen::Index>(r)) = *y[static_cast<std::size_t>(use[r])];
  }
  const auto sd = [](const Eigen::VectorXd& v) {
    return std::sqrt((v.array() - v.mean()).square().sum() / std::max<double>(1, v.size() - 1));
  };
  const double sy = sd(b);
  if (!(sy > 0)) return nlohmann::json::array();
  for (int j = 0; j < m; ++j) {
    if (!(sd(a.col(j)) > 0)) return nlohmann::json::array();
  }
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(b);
  std::vector<std::pair<double, std::string>> ranked;
  for (int j = 0; j < m; ++j) {
    ranked.emplace_back(c(j) * sd(a.col(j)) / sy, inputs[static_cast<std::size_t>(j)]);
  }
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& p, const auto& q) {
    return std::abs(p.first) > std::abs(q.first);
  });
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [coef, name] : ranked) out.push_back({{"input", name}, {"coefficient", coef}});
  return out;
}

}  // namespace

nlohmann::json StudySummary(const StudySpec& spec, long long planned, const StudyCsvRows& rows,
                            const StudyRunInfo& info) {
  const auto header = SplitCsvLine(rows.header).value_or(std::vector<std::string>{});
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  const std::vector<std::string> inputs = StudyInputNames(spec);
  std::vector<std::string> constraints;
  for (const std::string& h : header) {
    if (h.rfind("g:", 0) == 0) constraints.push_back(h.substr(2));
  }
  std::vector<std::vector<std::string>> table;
  for (const std::string& l : rows.lines) {
    if (auto f = SplitCsvLine(l); f && f->size() == header.size()) table.push_back(std::move(*f));
  }
  const auto field = [&](const std::vector<std::string>& r, const std::string& name) -> std::string {
    const auto it = col.find(name);
    return it == col.end() ? std::string() : r[it->second];
  };
  nlohmann::json s;
  s["points"] = planned;
  s["done"] = table.size();
  std::map<std::string, int> by_status;
  int feasible = 0, level1 = 0, evaluated = 0;
  std::optional<std::size_t> best;
  double best_objective = 0;
  Eigen::MatrixXd x(static_cast<Eigen::Index>(table.size()), static_cast<Eigen::Index>(inputs.size()));
  std::vector<std::optional<double>> objective(table.size());
  for (std::size_t r = 0; r < table.size(); ++r) {
    const auto& row = table[r];
    ++by_status[field(row, "status")];
    for (std::size_t j = 0; j < inputs.size(); ++j) {
      x(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(j)) =
          NumberOf(field(row, inputs[j])).value_or(0.0);
    }
    if (field(row, "feasible").empty()) continue;
    ++evaluated;
    const bool f = field(row, "feasible") == "1";
    feasible += f;
    level1 += field(row, "level") == "1";
    objective[r] = NumberOf(field(row, "objective"));
    if (f && objective[r] && (!best || *objective[r] < best_objective)) {
      best = r;
      best_objective = *objective[r];
    }
  }
  s["by_status"] = by_status;
  s["evaluated"] = evaluated;
  s["feasible"] = feasible;
  s["level1"] = level1;
  s["level1_fraction"] = table.empty() ? 0.0 : static_cast<double>(level1) / table.size();
  if (spec.kind == StudyKind::kMonteCarlo) {
    // Every point counts: one that could not be evaluated is not shown to be Level 1.
    s["probability_of_leaving_level1"] =
        table.empty() ? 0.0 : 1.0 - static_cast<double>(level1) / table.size();
  }
  if (best) {
    nlohmann::json b = {{"index", std::stoll(table[*best][0])}, {"objective", best_objective}};
    for (const std::string& in : inputs) b[in] = NumberOf(field(table[*best], in)).value_or(0.0);
    if (spec.kind == StudyKind::kMultistart) {
      for (const auto& v : DesignTable()) {
        b["final"][std::string(v.name)] =
            NumberOf(field(table[*best], fmt::format("final:{}", v.name))).value_or(0.0);
      }
    }
    s["best"] = b;
  }
  nlohmann::json cj = nlohmann::json::object();
  nlohmann::json sens = nlohmann::json::object();
  const bool rank = spec.kind == StudyKind::kGrid || spec.kind == StudyKind::kLhs;
  if (rank) sens["objective"] = Sensitivity(inputs, x, objective);
  for (const std::string& c : constraints) {
    std::vector<std::optional<double>> g(table.size());
    int known = 0, outside = 0, leaves = 0;
    double lo = 0, hi = 0;
    for (std::size_t r = 0; r < table.size(); ++r) {
      g[r] = NumberOf(field(table[r], "g:" + c));
      const auto level = NumberOf(field(table[r], "level:" + c));
      if (level && *level > 1) ++leaves;
      if (!g[r]) continue;
      lo = known ? std::min(lo, *g[r]) : *g[r];
      hi = known ? std::max(hi, *g[r]) : *g[r];
      ++known;
      outside += *g[r] > 0;
    }
    nlohmann::json e = {{"known", known}, {"violated", outside}};
    if (known) {
      e["min_g"] = lo;
      e["max_g"] = hi;
      e["violated_fraction"] = static_cast<double>(outside) / known;
    }
    if (!table.empty()) e["beyond_level1_fraction"] = static_cast<double>(leaves) / table.size();
    cj[c] = e;
    if (rank) sens["g:" + c] = Sensitivity(inputs, x, g);
  }
  s["constraints"] = cj;
  if (rank) s["sensitivity"] = sens;
  s["csv"] = info.csv_path;
  s["wall_s"] = info.wall_s;
  s["processes"] = info.processes;
  s["threads_per_process"] = info.threads;
  return s;
}

}  // namespace rotorhq::sessions
