// The points a study draws (grid, Latin hypercube, Monte Carlo), what they change in the model, one
// evaluated point, and the CSV row format.
#include "core/optimize/study.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/optimize/optimizer.hpp"
#include "tests/core/support/problems.hpp"

namespace rotorhq {
namespace {

StudySpec Grid() {
  StudySpec s;
  s.name = "map";
  s.csv = "map.csv";
  s.variables = {{"k_beta", 50000, 110000, 3}, {"k_zeta", 100000, 200000, 4}};
  return s;  // kind: grid, the default
}

// A Monte Carlo study of `points` draws of one parameter.
StudySpec MonteCarlo(StudyParameter parameter, int points) {
  StudySpec s;
  s.name = "mc";
  s.kind = StudyKind::kMonteCarlo;
  s.csv = "mc.csv";
  s.points = points;
  s.parameters = {std::move(parameter)};
  return s;
}

TEST(Study, GridIsTheFullFactorialWithTheLastVariableFastest) {
  const StudyPlan plan(Grid(), DesignBounds::Default());
  ASSERT_EQ(plan.size(), 12);
  EXPECT_EQ(plan.Inputs(0), (std::vector<double>{50000, 100000}));
  EXPECT_EQ(plan.Inputs(3), (std::vector<double>{50000, 200000}));  // ends exactly on the bound
  EXPECT_EQ(plan.Inputs(4), (std::vector<double>{80000, 100000}));
  EXPECT_EQ(plan.Inputs(11), (std::vector<double>{110000, 200000}));
  std::set<std::vector<double>> all;
  for (int i = 0; i < 12; ++i) all.insert(plan.Inputs(i));
  EXPECT_EQ(all.size(), 12u);
  Design d = DefaultDesign();
  Aircraft a;
  plan.Apply(5, d, a);
  EXPECT_EQ(d[kFlapStiffness], 80000);
  EXPECT_DOUBLE_EQ(d[kLagStiffness], 100000 + 100000.0 / 3);
  EXPECT_EQ(d[kGainRoll], DefaultDesign()[kGainRoll]);  // the rest is the session's
}

TEST(Study, LatinHypercubeHasExactlyOnePointInEveryStratumOfEveryVariable) {
  StudySpec s = Grid();
  s.kind = StudyKind::kLhs;
  s.points = 50;
  s.seed = 3;
  for (auto& v : s.variables) v.count = 0;
  s.variables.push_back({"k_p", -0.2, -0.05, 0});
  const StudyPlan plan(s, DesignBounds::Default());
  for (std::size_t j = 0; j < s.variables.size(); ++j) {
    std::vector<int> hits(50, 0);
    for (int i = 0; i < 50; ++i) {
      const StudyVariable& v = s.variables[j];
      const double u = (plan.Inputs(i)[j] - v.lower) / (v.upper - v.lower);
      ASSERT_GT(u, 0.0);
      ASSERT_LT(u, 1.0);
      ++hits[static_cast<std::size_t>(u * 50)];
    }
    EXPECT_TRUE(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; })) << j;
  }
  // The same seed draws the same points (in any process); another seed others.
  const StudyPlan again(s, DesignBounds::Default());
  s.seed = 4;
  const StudyPlan other(s, DesignBounds::Default());
  EXPECT_EQ(plan.Inputs(17), again.Inputs(17));
  EXPECT_NE(plan.Inputs(17), other.Inputs(17));
}

TEST(Study, MonteCarloDrawsHaveTheirDistributionsMoments) {
  StudySpec s;
  s.name = "robust";
  s.kind = StudyKind::kMonteCarlo;
  s.csv = "r.csv";
  s.points = 20000;
  s.parameters = {{"ixx", Distribution::kNormal, 1433, 143.3},
                  {"hinge_offset", Distribution::kUniform, 0.005, 0.02}};
  const StudyPlan plan(s, DesignBounds::Default());
  double m0 = 0, s0 = 0, m1 = 0, lo = 1, hi = 0;
  for (int i = 0; i < s.points; ++i) {
    const auto x = plan.Inputs(i);
    m0 += x[0];
    s0 += x[0] * x[0];
    m1 += x[1];
    lo = std::min(lo, x[1]);
    hi = std::max(hi, x[1]);
  }
  const double n = s.points;
  m0 /= n;
  const double sd0 = std::sqrt(s0 / n - m0 * m0);
  // Within 4 standard errors of the mean, 2 % of the standard deviation.
  EXPECT_NEAR(m0, 1433, 4 * 143.3 / std::sqrt(n));
  EXPECT_NEAR(sd0, 143.3, 0.02 * 143.3);
  EXPECT_NEAR(m1 / n, 0.0125, 4 * (0.015 / std::sqrt(12.0)) / std::sqrt(n));
  EXPECT_GE(lo, 0.005);
  EXPECT_LE(hi, 0.02);
  // Points are drawn by their index alone: a study of 10 points has the first 10 of this one's.
  s.points = 10;
  EXPECT_EQ(StudyPlan(s, DesignBounds::Default()).Inputs(9), plan.Inputs(9));
}

TEST(Study, LockNumberIsRhoAcR4OverTheBladeInertia) {
  const UncertainQuantity* q = FindUncertainQuantity("lock_number");
  ASSERT_NE(q, nullptr);
  Aircraft a;
  const RotorParameters& r = a.rotor;
  const double chord = r.solidity * 3.14159265358979323846 * r.radius_m / r.num_blades;
  const double gamma = 1.225 * r.lift_slope_per_rad * chord * std::pow(r.radius_m, 4) /
                       r.blade_inertia_kg_m2;
  EXPECT_NEAR(q->get(a), gamma, 1e-12 * gamma);
  q->set(a, 1.1 * gamma);  // a 10 % higher Lock number is a 10 % lighter blade
  EXPECT_NEAR(a.rotor.blade_inertia_kg_m2, Aircraft{}.rotor.blade_inertia_kg_m2 / 1.1, 1e-9);
  EXPECT_NEAR(q->get(a), 1.1 * gamma, 1e-12 * gamma);
}

TEST(Study, ValidationNamesTheFirstProblem) {
  auto message = [](const StudySpec& s) {
    try {
      ValidateStudy(s, DesignBounds::Default());
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  StudySpec s = Grid();
  EXPECT_EQ(message(s), "");
  s.variables[1].count = 1;
  EXPECT_EQ(message(s), "variables[1].count: must be from 2 to 10000, not 1.");
  s = Grid();
  s.variables[0].name = "kbeta";
  EXPECT_NE(message(s).find("unknown design variable \"kbeta\""), std::string::npos);
  s = Grid();
  s.variables[0].upper = 1e9;
  EXPECT_NE(message(s).find("leaves k_beta's bounds"), std::string::npos);
  s = Grid();
  s.variables.push_back({"k_p", -0.2, -0.1, 2});
  s.variables.push_back({"k_q", -0.2, -0.1, 2});
  EXPECT_NE(message(s).find("1 to 3 design variables"), std::string::npos);
  s = Grid();
  s.kind = StudyKind::kMonteCarlo;
  EXPECT_NE(message(s).find("draws model parameters"), std::string::npos);
  s.variables.clear();
  s.points = 5;
  s.parameters = {{"ixx", Distribution::kNormal, 1000, -1}};
  EXPECT_NE(message(s).find("standard deviation must be positive"), std::string::npos);
  s.parameters = {{"ixx", Distribution::kNormal, 1000, 1}, {"ixx", Distribution::kNormal, 1, 1}};
  EXPECT_NE(message(s).find("listed twice"), std::string::npos);
}

TEST(Study, APointIsTheEvaluationOfItsDesignAndAircraft) {
  const Problem p = testing::DefaultProblem();
  const StudyPlan plan(MonteCarlo({"iyy", Distribution::kUniform, 4000, 6000}, 2),
                       DesignBounds::Default());
  const StudyRow row = RunStudyPoint(p, DefaultDesign(), DesignBounds::Default(), {}, plan, 1);
  // The independent computation: the same aircraft evaluated directly.
  Problem q = p;
  q.aircraft.fuselage.iyy_kg_m2 = plan.Inputs(1)[0];
  const Evaluation ev = Evaluate(q, DefaultDesign());
  ASSERT_TRUE(ev.ok());
  ASSERT_EQ(row.status, "ok");
  ASSERT_EQ(row.g.size(), ev.constraints.size());
  for (std::size_t j = 0; j < row.g.size(); ++j) {
    ASSERT_TRUE(row.g[j].has_value()) << ev.constraints[j].name;
    EXPECT_EQ(*row.g[j], ev.constraints[j].value) << ev.constraints[j].name;
  }
  EXPECT_EQ(row.objective, ev.goal());
  EXPECT_EQ(row.feasible, ev.feasible);
  const auto& base = testing::DefaultEvaluated().ev.constraints;
  ASSERT_EQ(base[1].name, "pitch quickness");
  EXPECT_NE(*row.g[1], base[1].value);  // the pitch inertia mattered
}

TEST(Study, AnUnusableModelIsARowWithAStatusNotAHole) {
  const Problem p = testing::DefaultProblem();
  const StudySpec s = MonteCarlo({"hinge_offset", Distribution::kUniform, -0.2, -0.1}, 1);
  const StudyPlan plan(s, DesignBounds::Default());
  const StudyRow row = RunStudyPoint(p, DefaultDesign(), DesignBounds::Default(), {}, plan, 0);
  EXPECT_EQ(row.status, "invalid");
  EXPECT_NE(row.message.find("hinge"), std::string::npos) << row.message;
  EXPECT_FALSE(row.evaluated);
  EXPECT_EQ(row.g.size(), p.constraints.size());
  const std::string line = StudyCsvLine(row);
  const auto fields = SplitCsvLine(line);
  ASSERT_TRUE(fields);
  const auto header = SplitCsvLine(StudyCsvHeader(s, p));
  ASSERT_TRUE(header);
  EXPECT_EQ(fields->size(), header->size());
  EXPECT_EQ((*fields)[2], "invalid");
  EXPECT_EQ((*fields)[3], "");  // feasible: unknown, not false
}

TEST(Study, CsvNumbersReadBackExactlyAndTextIsQuoted) {
  StudyRow row;
  row.index = 7;
  row.inputs = {0.1, -1.0 / 3, 1e-300};
  row.status = "ok";
  row.evaluated = true;
  row.objective = 12.345678901234567;
  row.g = {std::nullopt, 2.0 / 3};
  row.levels = {std::nullopt, 2};
  row.message = "a \"quoted\", comma";
  const auto f = SplitCsvLine(StudyCsvLine(row));
  ASSERT_TRUE(f);
  EXPECT_EQ((*f)[0], "7");
  EXPECT_EQ(std::stod((*f)[2]), -1.0 / 3);
  EXPECT_EQ(std::stod((*f)[3]), 1e-300);
  EXPECT_EQ(std::stod((*f)[7]), 12.345678901234567);
  EXPECT_EQ((*f)[10], "");
  EXPECT_EQ(std::stod((*f)[11]), 2.0 / 3);
  EXPECT_EQ((*f)[12], "");
  EXPECT_EQ((*f)[13], "2");
  EXPECT_EQ(f->size(), 15u);
  EXPECT_EQ(f->back(), "a \"quoted\", comma");
  EXPECT_FALSE(SplitCsvLine("3,0.5,\"torn"));
}

}  // namespace
}  // namespace rotorhq
