// Table 1: the CPU cost of one component of the roll quickness gradient, by method, beside the
// paper's (CPU s per component, relative cost with full = 100).
#include <fmt/format.h>

#include <algorithm>
#include <array>

#include "src/reproduce/output.hpp"
#include "src/reproduce/studies.hpp"

namespace rotorhq::cli::reproduce {
namespace {

struct PaperTable1Row {
  GradientMethod method;
  const char* model;
  double cpu_s;
  double relative;
};
constexpr std::array<PaperTable1Row, 5> kPaperTable1 = {
    {{GradientMethod::kFull, "Full nonlinear", 308, 100.0},
     {GradientMethod::kTf21, "Two-pole/one-zero", 7, 2.3},
     {GradientMethod::kSs4, "Four-state", 5, 1.6},
     {GradientMethod::kSs10, "Ten-state", 8, 2.6},
     {GradientMethod::kSs14, "Fourteen-state", 12, 3.9}}};

const PaperTable1Row* PaperRow(GradientMethod m) {
  const PaperTable1Row* paper = nullptr;
  for (const auto& p : kPaperTable1) {
    if (p.method == m) paper = &p;
  }
  return paper;
}

bool IsLowOrder(GradientMethod m) { return !IsFullModelMethod(m); }

// The cost of one method: medians over the repeats (ms CPU).
struct CostRow {
  GradientMethod method;
  bool ok = true;
  std::string message;
  int components = 0;
  double excl_ms = 0, incl_ms = 0, baseline_ms = 0, total_ms = 0;
  double min_excl_ms = 0, max_excl_ms = 0;
  double rel_ex = 0, rel_in = 0;  // relative to full = 100
};

struct Table1Result {
  int repeats = 1;
  std::vector<CostRow> rows;              // kAllMethods order; full first
  std::vector<QuicknessGradient> firsts;  // each method's gradient of the first repeat
  double ratio = 0, ratio_in = 0;         // full / tf31, excluding and including linearization
};

// One method's cost, measured `repeats` times on fresh perturbation sets.
CostRow MeasureMethod(Context& ctx, const Evaluation& base, GradientMethod m, int repeats,
                      std::vector<QuicknessGradient>& firsts) {
  CostRow row;
  row.method = m;
  std::vector<double> ex, in, bl, tot, per_min, per_max;
  for (int r = 0; r < repeats; ++r) {
    // A fresh perturbation set per run: nothing is reused from another method.
    PerturbationSet set(ctx.problem, base, ctx.MakeGradientOptions());
    const double t0 = ThreadCpuSeconds();
    const QuicknessGradient g = QuicknessConstraintGradient(set, kRollQuickness, m);
    const double total = ThreadCpuSeconds() - t0;
    if (r == 0) firsts.push_back(g);
    if (!g.ok) {
      row.ok = false;
      row.message = g.message;
    }
    double e = 0, i = 0, lo = 1e300, hi = 0;
    int n = 0;
    for (const auto& c : g.components) {
      if (!c.ok) continue;
      e += c.method_seconds;
      i += c.seconds_including_linearization();
      lo = std::min(lo, c.method_seconds);
      hi = std::max(hi, c.method_seconds);
      ++n;
    }
    row.components = n;
    if (n == 0) break;
    ex.push_back(1e3 * e / n);
    in.push_back(1e3 * i / n);
    bl.push_back(1e3 * g.baseline_seconds);
    tot.push_back(1e3 * total);
    per_min.push_back(1e3 * lo);
    per_max.push_back(1e3 * hi);
  }
  row.excl_ms = Median(ex);
  row.incl_ms = Median(in);
  row.baseline_ms = Median(bl);
  row.total_ms = Median(tot);
  row.min_excl_ms = Median(per_min);
  row.max_excl_ms = Median(per_max);
  return row;
}

Table1Result ComputeTable1(Context& ctx) {
  const Evaluation& base = ctx.Baseline();
  Table1Result t;
  t.repeats = ctx.options.quick ? 1 : 3;
  for (GradientMethod m : kAllMethods) {
    ctx.Progress(fmt::format("table1: {} gradients", ToString(m)));
    t.rows.push_back(MeasureMethod(ctx, base, m, t.repeats, t.firsts));
  }
  const CostRow& full = t.rows.front();
  const CostRow* tf31 = &t.rows.front();
  for (CostRow& r : t.rows) {
    r.rel_ex = 100 * r.excl_ms / full.excl_ms;
    r.rel_in = 100 * r.incl_ms / full.incl_ms;
    if (r.method == GradientMethod::kTf31) tf31 = &r;
  }
  t.ratio = full.excl_ms / tf31->excl_ms;
  t.ratio_in = full.incl_ms / tf31->incl_ms;
  return t;
}

void PrintCostRow(Context& ctx, const CostRow& r) {
  const PaperTable1Row* paper = PaperRow(r.method);
  const std::string paper_cpu = paper ? fmt::format("{:g}", paper->cpu_s) : "";
  const std::string paper_rel = paper ? fmt::format("{:.1f}", paper->relative) : "";
  const char* model = paper ? paper->model : "";
  if (r.components == 0) {
    ctx.Print("  {:<13} {:>10} {:>9} {:>10} {:>9} {:>10}   {:<18} {:>8} {:>9}   FAILED: {}\n",
              ToString(r.method), "-", "-", "-", "-", "-", model, paper_cpu, paper_rel, r.message);
    return;
  }
  ctx.Print("  {:<13} {:>10.3f} {:>9.2f} {:>10.3f} {:>9.2f} {:>10}   {:<18} {:>8} {:>9}{}\n",
            ToString(r.method), r.excl_ms, r.rel_ex, r.incl_ms, r.rel_in,
            IsLowOrder(r.method) ? Fixed(r.baseline_ms, 3) : "-", model, paper_cpu, paper_rel,
            r.ok ? "" : "   (partly failed: " + r.message + ")");
}

void PrintTable1(Context& ctx, const Table1Result& t) {
  ctx.Print(
      "\nTable 1 - CPU time of one component of the roll quickness gradient, default design, 0.1 % "
      "steps\n");
  ctx.Print(
      "  (median over {} run{} of the average over the {} components; this machine; the baseline "
      "evaluation itself costs {:.1f} ms CPU)\n\n",
      t.repeats, t.repeats == 1 ? "" : "s", kNumDesignVariables, 1e3 * ctx.baseline_cpu_s());
  ctx.Print("  {:<13} {:>10} {:>9} {:>10} {:>9} {:>10}   {:<18} {:>8} {:>9}\n", "method", "ms/comp",
            "rel.", "ms +lin", "rel.", "baseline", "paper: model", "CPU s", "rel.");
  ctx.Print("  {:<13} {:>10} {:>9} {:>10} {:>9} {:>10}   {:<18} {:>8} {:>9}\n", "", "(excl.)",
            "full=100", "(incl.)", "full=100", "ms (once)", "", "", "full=100");
  for (const CostRow& r : t.rows) PrintCostRow(ctx, r);
  ctx.Print(
      "\n  full / tf31 = {:.0f}x excluding the perturbed trim + linearization (goal >= 50x; the "
      "paper's factor is about 50, 308 s / 7 s = 44x for its two-pole/one-zero fit), {:.1f}x "
      "including it.\n",
      t.ratio, t.ratio_in);
  ctx.Print(
      "  'excl.' assumes the perturbed A and B are available from the small-amplitude constraints "
      "(the paper's assumption); for full the trim and the nonlinear manoeuvre are the method "
      "itself.\n");
  for (const CostRow& r : t.rows) {
    if (!r.ok) ctx.Print("  {} failed: {}.\n", ToString(r.method), r.message);
  }
}

std::string Table1Csv(const Table1Result& t) {
  Csv csv({"method", "description", "ok", "components",
           "cpu_ms_per_component_excluding_perturbed_linearization",
           "cpu_ms_per_component_including_perturbed_linearization", "relative_excluding_full_100",
           "relative_including_full_100", "baseline_low_order_cpu_ms", "whole_gradient_cpu_ms",
           "paper_model", "paper_cpu_s", "paper_relative", "note"});
  for (const CostRow& r : t.rows) {
    const PaperTable1Row* paper = PaperRow(r.method);
    std::string note = r.ok ? "" : "failed: " + r.message;
    if (r.ok && r.method == GradientMethod::kFullCentral)
      note = "two nonlinear runs per component (accuracy reference)";
    csv.Add({std::string(ToString(r.method)), std::string(Describe(r.method)), Bool(r.ok),
             std::to_string(r.components), Num(r.excl_ms), Num(r.incl_ms), Num(r.rel_ex),
             Num(r.rel_in), IsLowOrder(r.method) ? Num(r.baseline_ms) : "", Num(r.total_ms),
             paper ? paper->model : "", paper ? Num(paper->cpu_s) : "",
             paper ? Num(paper->relative) : "", note});
  }
  return csv.text();
}

Json Table1Json(const Table1Result& t) {
  Json rows = Json::array();
  for (const CostRow& r : t.rows) {
    const PaperTable1Row* paper = PaperRow(r.method);
    rows.push_back(
        {{"method", std::string(ToString(r.method))},
         {"ok", r.ok},
         {"message", r.message},
         {"components", r.components},
         {"cpu_ms_per_component", JNum(r.excl_ms)},
         {"cpu_ms_per_component_including_linearization", JNum(r.incl_ms)},
         {"relative", JNum(r.rel_ex)},
         {"relative_including_linearization", JNum(r.rel_in)},
         {"baseline_low_order_cpu_ms", IsLowOrder(r.method) ? JNum(r.baseline_ms) : Json(nullptr)},
         {"paper_cpu_s", paper ? Json(paper->cpu_s) : Json(nullptr)},
         {"paper_relative", paper ? Json(paper->relative) : Json(nullptr)}});
  }
  return rows;
}

}  // namespace

void Table1(Context& ctx) {
  const Table1Result t = ComputeTable1(ctx);
  PrintTable1(ctx, t);
  MethodGradients acc;
  for (const QuicknessGradient& g : t.firsts) {
    if (g.method != GradientMethod::kFullCentral) acc.push_back({g.method, &g});
  }
  PrintAccuracy(ctx, "accuracy of each method's baseline model at the default design", acc);
  ctx.Write("table1.csv", Table1Csv(t));
  ctx.results["table1"] = {{"repeats", t.repeats},
                           {"accuracy", AccuracyJson(acc)},
                           {"baseline_evaluation_cpu_ms", 1e3 * ctx.baseline_cpu_s()},
                           {"rows", Table1Json(t)},
                           {"full_over_tf31", JNum(t.ratio)},
                           {"full_over_tf31_including_linearization", JNum(t.ratio_in)}};
}

}  // namespace rotorhq::cli::reproduce
