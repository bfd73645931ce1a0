#include "sessions/study_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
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

std::string StudyBasis(const Session& session, const StudySpec& spec,
                       const std::string& session_path) {
  // The session without what does not change a row (its name, history, notes, view, studies, the
  // start of its design history), in its one serialized form.
  Session b = session;
  b.name.clear();
  b.history.clear();
  b.notes.clear();
  b.view = nlohmann::json::object();
  b.studies.clear();
  b.initial_design = b.design;
  b.links = Session::DefaultLinks();
  if (spec.kind != StudyKind::kMultistart) b.optimizer = OptimizerSettings{};
  std::string text = SerializeSession(b);
  if (session.spec_file) {
    std::string spec_path = *session.spec_file;
    if (!spec_path.empty() && spec_path[0] != '/' && !session_path.empty())
      spec_path = FolderOf(session_path) + "/" + spec_path;
    try {
      text += ReadWholeFile(spec_path, "spec file");
    } catch (const FileError&) {
      text += "unreadable spec file " + spec_path;
    }
  }
  // FNV-1a, 64 bits.
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  return fmt::format("{:016x}", h);
}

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
                               StudyCsvMode mode, std::string basis)
    : path_(std::move(path)), header_(std::move(header)), basis_(std::move(basis)) {
  // The advisory lock: a second run writing the same file would interleave rows. The lock file
  // is removed when the writer goes, so a lock taken on a file that was just removed is taken
  // again on the file now at the path (otherwise two runs could each hold "the" lock).
  const std::string lock_path = path_ + ".lock";
  for (int attempt = 0; attempt < 100 && lock_fd_ < 0; ++attempt) {
    const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) {
      throw FileError(
          fmt::format("Cannot create the study CSV '{}': {}.", path_, std::strerror(errno)));
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd);
      throw FileError(fmt::format(
          "The study CSV '{}' is being written by another rotorhq study (it holds '{}').", path_,
          lock_path));
    }
    struct stat held {}, now {};
    if (::fstat(fd, &held) == 0 && ::stat(lock_path.c_str(), &now) == 0 &&
        held.st_ino == now.st_ino && held.st_dev == now.st_dev) {
      lock_fd_ = fd;
    } else {
      ::close(fd);
    }
  }
  if (lock_fd_ < 0) throw FileError(fmt::format("Cannot lock the study CSV '{}'.", path_));
  try {
    Load(plan, mode);
  } catch (...) {
    // A constructor that throws has no destructor run: give the lock back (and its file) here.
    if (fd_ >= 0) ::close(fd_);
    ::unlink(lock_path.c_str());
    ::close(lock_fd_);
    throw;
  }
}

void StudyCsvWriter::Load(const StudyPlan& plan, StudyCsvMode mode) {
  const bool exists = ::access(path_.c_str(), F_OK) == 0;
  StudyCsvRows old;
  if (exists) old = ReadStudyCsv(path_);
  const bool has_rows = !old.lines.empty() || old.torn_last_line;
  const bool empty = !exists || (old.header.empty() && !has_rows);
  if (!empty && mode != StudyCsvMode::kOverwrite && old.header != header_) {
    throw FileError(fmt::format(
        "The file '{}' is not this study's CSV (its first line is not this study's header: another "
        "study's inputs or constraints, or not a study CSV); it was left as it is, give another file "
        "with -o or --overwrite.",
        path_));
  }
  if (has_rows && mode == StudyCsvMode::kNew) {
    throw FileError(fmt::format(
        "The study CSV '{}' already has {} row(s); --resume continues that run, --overwrite starts "
        "it again, or give another file with -o.",
        path_, old.lines.size()));
  }
  const std::string basis_path = path_ + ".basis";
  if (mode != StudyCsvMode::kResume || empty) {
    // What the rows are computed for, beside them, before the first row.
    WriteFileAtomically(basis_path, "rotorhq study basis " + basis_ + "\n", "study basis file",
                        {.overwrite = true, .keep_backup = false});
    OpenForAppend(true);
    return;
  }
  if (has_rows) {
    std::string recorded;
    try {
      recorded = ReadFileLimited(basis_path, "study basis file", 4096);
    } catch (const FileError&) {
      throw FileError(fmt::format(
          "The study CSV '{}' has rows but no '{}' saying what they were computed for; it was left "
          "as it is, --overwrite starts it again.",
          path_, basis_path));
    }
    if (recorded != "rotorhq study basis " + basis_ + "\n") {
      throw FileError(fmt::format(
          "The study CSV '{}' was computed for another design, aircraft or problem than the "
          "session's now (its '{}' differs); resuming would mix the two: it was left as it is, "
          "--overwrite starts it again.",
          path_, basis_path));
    }
  }
  const auto header_fields = SplitCsvLine(header_);
  const std::size_t num_fields = header_fields ? header_fields->size() : 0;
  const std::size_t num_inputs = StudyInputNames(plan.spec()).size();
  std::vector<std::string> kept;
  for (std::size_t n = 0; n < old.lines.size(); ++n) {
    const std::string& line = old.lines[n];
    const auto fields = SplitCsvLine(line);
    const std::size_t line_no = n + 2;
    long long index = -1;
    bool ok = fields && fields->size() == num_fields;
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
      throw FileError(fmt::format("The study CSV '{}' line {}: not a row of this study ({}); it was "
                                  "left as it is.",
                                  path_, line_no,
                                  !fields || fields->size() != num_fields
                                      ? fmt::format("{} fields where the header has {}",
                                                    fields ? fields->size() : 0, num_fields)
                                      : fmt::format("its index is not one of 0..{}", plan.size() - 1)));
    }
    // Every field but the status and the message is a number or empty.
    for (std::size_t k = 1; k < fields->size(); ++k) {
      const std::string& name = (*header_fields)[k];
      if (name == "status" || name == "message" || (*fields)[k].empty()) continue;
      if (!NumberOf((*fields)[k])) {
        throw FileError(fmt::format("The study CSV '{}' line {}: \"{}\" is not a number ({}); it "
                                    "was left as it is.",
                                    path_, line_no, (*fields)[k], name));
      }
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
  if (!failure_.empty()) throw FileError(failure_);
  const off_t good = ::lseek(fd_, 0, SEEK_END);
  if (!WriteAll(fd_, line + "\n")) {
    failure_ = fmt::format("Cannot write the study CSV '{}': {}; the rows written before are kept "
                           "(--resume continues).",
                           path_, std::strerror(errno));
    if (good >= 0 && ::ftruncate(fd_, good) != 0) {
      // The partial row stays; --resume then drops it as torn.
    }
    throw FileError(failure_);
  }
  done_.insert(index);
  if (Now() - last_sync_ >= 1.0) Sync();
}

void StudyCsvWriter::Sync() {
  if (::fdatasync(fd_) != 0 && errno != EINVAL) {
    failure_ = fmt::format("Cannot write the study CSV '{}' to disk: {}; --resume continues.",
                           path_, std::strerror(errno));
    throw FileError(failure_);
  }
  last_sync_ = Now();
}

StudyCsvRows StudyCsvWriter::Finish() {
  if (!failure_.empty()) throw FileError(failure_);
  Sync();
  StudyCsvRows rows = ReadStudyCsv(path_);
  const auto by_index = [](const std::string& a, const std::string& b) {
    return IndexOf(a) < IndexOf(b);
  };
  ::close(fd_);
  fd_ = -1;
  if (!std::is_sorted(rows.lines.begin(), rows.lines.end(), by_index)) {
    std::stable_sort(rows.lines.begin(), rows.lines.end(), by_index);
    std::string text = header_ + "\n";
    for (const std::string& l : rows.lines) text += l + "\n";
    WriteFileAtomically(path_, text, "study CSV", {.overwrite = true, .keep_backup = false});
  }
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

// The 95 % Wilson score interval of a proportion k / n (n > 0): what n draws say of a probability.
nlohmann::json Wilson(int k, int n) {
  const double z = 1.959963984540054, p = static_cast<double>(k) / n, z2 = z * z / n;
  const double centre = (p + z2 / 2) / (1 + z2);
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n)) / (1 + z2);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

// A Monte Carlo column's distribution: mean, standard deviation, the 5th, 50th and 95th percentiles
// (linear between order statistics), and the 95 % interval of its violated fraction.
void AddDistribution(nlohmann::json& e, const std::vector<std::optional<double>>& values,
                     int violated, int known) {
  std::vector<double> v;
  for (const auto& x : values) {
    if (x) v.push_back(*x);
  }
  if (v.empty()) return;
  std::sort(v.begin(), v.end());
  double mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double var = 0;
  for (double x : v) var += (x - mean) * (x - mean);
  const double sd = v.size() > 1 ? std::sqrt(var / static_cast<double>(v.size() - 1)) : 0.0;
  auto percentile = [&v](double q) {
    const double at = q * static_cast<double>(v.size() - 1);
    const auto i = static_cast<std::size_t>(at);
    return i + 1 < v.size() ? v[i] + (at - static_cast<double>(i)) * (v[i + 1] - v[i]) : v.back();
  };
  e["mean"] = mean;
  e["sd"] = sd;
  e["p05"] = percentile(0.05);
  e["p50"] = percentile(0.50);
  e["p95"] = percentile(0.95);
  e["violated_ci95"] = Wilson(violated, known);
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
  int feasible = 0, level1 = 0, evaluated = 0, determined = 0, undetermined = 0;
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
    if (field(row, "level").empty()) {
      ++undetermined;
    } else {
      ++determined;
      level1 += field(row, "level") == "1";
    }
    objective[r] = NumberOf(field(row, "objective"));
    if (f && objective[r] && (!best || *objective[r] < best_objective)) {
      best = r;
      best_objective = *objective[r];
    }
  }
  s["by_status"] = by_status;
  s["evaluated"] = evaluated;
  s["feasible"] = feasible;
  // The design's Level (the worst of the optimized criteria graded in Levels) where it is known:
  // over the rows whose Level is determined; the others are counted, not guessed.
  s["level1"] = level1;
  s["level_determined"] = determined;
  s["level_undetermined"] = undetermined;
  s["not_evaluated"] = static_cast<int>(table.size()) - evaluated;
  if (determined > 0) {
    s["level1_fraction"] = static_cast<double>(level1) / determined;
    if (spec.kind == StudyKind::kMonteCarlo) {
      s["probability_of_leaving_level1"] = 1.0 - static_cast<double>(level1) / determined;
    }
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
    int known = 0, outside = 0, leaves = 0, graded = 0;
    double lo = 0, hi = 0;
    for (std::size_t r = 0; r < table.size(); ++r) {
      g[r] = NumberOf(field(table[r], "g:" + c));
      const auto level = NumberOf(field(table[r], "level:" + c));
      if (level) ++graded;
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
      if (spec.kind == StudyKind::kMonteCarlo) AddDistribution(e, g, outside, known);
    }
    // Over the rows where the criterion has a Level (none for stability margins, attitude holds).
    if (graded) e["beyond_level1_fraction"] = static_cast<double>(leaves) / graded;
    cj[c] = e;
    if (rank) sens["g:" + c] = Sensitivity(inputs, x, g);
  }
  s["constraints"] = cj;
  if (spec.kind == StudyKind::kMonteCarlo) {
    int n = 0;
    for (const auto& v : objective) n += v.has_value();
    if (n) {
      nlohmann::json oj = nlohmann::json::object();
      AddDistribution(oj, objective, 0, n);
      oj.erase("violated_ci95");
      s["objective_distribution"] = oj;
    }
    if (determined > 0) {
      s["probability_of_leaving_level1_ci95"] = Wilson(determined - level1, determined);
    }
  }
  if (rank) s["sensitivity"] = sens;
  s["csv"] = info.csv_path;
  s["wall_s"] = info.wall_s;
  s["processes"] = info.processes;
  s["threads_per_process"] = info.threads;
  return s;
}

}  // namespace rotorhq::sessions
