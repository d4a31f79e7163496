// Damage criteria (targets[].criteria): the case-file keys and their errors, the evaluation and
// signed margins on hand-made results, the tallies and Wilson intervals against direct counts,
// the exceedance curves, and samples.csv's criterion columns read back.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "io/case/case_file.hpp"
#include "io/outputs/exceedance_csv.hpp"
#include "io/outputs/samples_csv.hpp"
#include "io/results/criteria_eval.hpp"
#include "io/results/tally.hpp"
#include "kernel/error.hpp"
#include "kernel/vec3.hpp"

namespace icetraj::io {
namespace {

namespace fs = std::filesystem;

/// A 3dof case with one target whose criteria are `criteria` (YAML lines under the target).
std::string caseWith(const std::string& criteria, const std::string& units = "si", const std::string& mc = "") {
  return "units: " + units + R"yaml(
model: 3dof
flowfield: {type: uniform, velocity: [0, 0, 0]}
fragment: {shape: square_plate, length: 0.1, thickness: 0.01}
aero: {model: none}
release: {position: [0, 0, 0], velocity: [20, 0, 0]}
stop: {plane: {axis: x, at: 10}}
targets:
  - name: inlet
    circle: {center: [10, 0, 0], diameter: 1}
)yaml" + criteria + mc;
}

std::string errorOf(const std::string& text) {
  try {
    parseCase(text, "c.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

TEST(CriteriaCaseFile, ReadsConditionsInSIWithTheirUnits) {
  const Case c = parseCase(caseWith(R"yaml(    criteria:
      - {name: damaging, kinetic_energy: ">= 40 J", mass: ">= 100 g"}
      - {name: slow, speed: "< 20 kt", momentum: "<=0.5 N*s"}
)yaml"),
                           "c.yaml");
  ASSERT_EQ(c.targets[0].criteria.size(), 2u);
  const CriterionSpec& d = c.targets[0].criteria[0];
  EXPECT_EQ(d.name, "damaging");
  EXPECT_EQ(d.line, 12);
  ASSERT_EQ(d.conditions.size(), 2u);
  EXPECT_EQ(d.conditions[0].quantity, CriterionQuantity::KineticEnergy);
  EXPECT_EQ(d.conditions[0].op, CriterionOp::Ge);
  EXPECT_DOUBLE_EQ(d.conditions[0].threshold, 40.0);
  EXPECT_EQ(d.conditions[1].quantity, CriterionQuantity::Mass);
  EXPECT_DOUBLE_EQ(d.conditions[1].threshold, 0.1);
  const CriterionSpec& s = c.targets[0].criteria[1];
  EXPECT_EQ(s.conditions[0].op, CriterionOp::Lt);
  EXPECT_NEAR(s.conditions[0].threshold, 20 * 1852.0 / 3600.0, 1e-12);
  EXPECT_EQ(s.conditions[1].quantity, CriterionQuantity::Momentum);
  EXPECT_EQ(s.conditions[1].op, CriterionOp::Le);
  EXPECT_DOUBLE_EQ(s.conditions[1].threshold, 0.5);
  EXPECT_EQ(toString(d.conditions[0]), ">= 40 J");
}

TEST(CriteriaCaseFile, BareNumbersFollowTheUnitSystem) {
  const std::string crit = "    criteria:\n      - {name: e, kinetic_energy: \"> 10\", mass: \">= 2\", momentum: \"> 1\", speed: \"> 3\"}\n";
  const CriterionSpec si = parseCase(caseWith(crit), "c.yaml").targets[0].criteria[0];
  EXPECT_DOUBLE_EQ(si.conditions[0].threshold, 10.0);
  EXPECT_DOUBLE_EQ(si.conditions[1].threshold, 2.0);
  const CriterionSpec us = parseCase(caseWith(crit, "us"), "c.yaml").targets[0].criteria[0];
  const double ft = 0.3048, slug = 14.59390293720636;
  EXPECT_NEAR(us.conditions[0].threshold, 10 * slug * ft * ft, 1e-9);  // ft lbf
  EXPECT_NEAR(us.conditions[1].threshold, 2 * slug, 1e-9);
  EXPECT_NEAR(us.conditions[2].threshold, slug * ft, 1e-9);
  EXPECT_NEAR(us.conditions[3].threshold, 3 * ft, 1e-12);
}

TEST(CriteriaCaseFile, ErrorsNameTheKeyAndTheLine) {
  auto crit = [](const std::string& body) { return caseWith("    criteria:\n      - " + body + "\n"); };
  // A unit of the wrong dimension.
  std::string e = errorOf(crit("{name: d, kinetic_energy: \">= 100 g\"}"));
  EXPECT_HAS(e, "targets[0].criteria[0].kinetic_energy: expected an energy (e.g. J), got \"100 g\" (a mass)");
  EXPECT_HAS(e, "c.yaml:12");
  EXPECT_HAS(errorOf(crit("{name: d, mass: \">= 40 J\"}")), "expected a mass (e.g. kg), got \"40 J\" (an energy or torque)");
  EXPECT_HAS(errorOf(crit("{name: d, momentum: \">= 4 m/s\"}")), "expected a momentum");
  EXPECT_HAS(errorOf(crit("{name: d, speed: \">= 4 kg\"}")), "expected a speed");
  // An unknown quantity, with the valid keys.
  e = errorOf(crit("{name: d, energy: \">= 40 J\"}"));
  EXPECT_HAS(e, "targets[0].criteria[0].energy: unknown key");
  EXPECT_HAS(e, "kinetic_energy, mass, momentum, speed");
  EXPECT_HAS(errorOf(crit("{name: d, speed_rel: \">= 4 m/s\"}")), "the impact speed on the airplane is \"speed\"");
  // Bad operators.
  e = errorOf(crit("{name: d, kinetic_energy: \"=> 40 J\"}"));
  EXPECT_HAS(e, "targets[0].criteria[0].kinetic_energy: expected \"<op> <value> <unit>\" with op one of >=, >, <=, <");
  EXPECT_HAS(e, "c.yaml:12");
  EXPECT_HAS(errorOf(crit("{name: d, kinetic_energy: \"40 J\"}")), "with op one of");
  EXPECT_HAS(errorOf(crit("{name: d, kinetic_energy: \">=\"}")), "expected a value after \">=\"");
  EXPECT_HAS(errorOf(crit("{name: d, kinetic_energy: \">= forty J\"}")), "targets[0].criteria[0].kinetic_energy");
  EXPECT_HAS(errorOf(crit("{name: d, kinetic_energy: [1, 2]}")), "expected a condition such as");
  // No condition, no name, a duplicate name, a name with a dot.
  EXPECT_HAS(errorOf(crit("{name: d}")), "targets[0].criteria[0]: criterion \"d\" has no condition");
  EXPECT_HAS(errorOf(crit("{mass: \"> 1 g\"}")), "targets[0].criteria[0].name: required key is missing");
  EXPECT_HAS(errorOf(caseWith("    criteria:\n      - {name: d, mass: \"> 1 g\"}\n      - {name: d, mass: \"> 2 g\"}\n")),
             "targets[0].criteria[1]: target \"inlet\": duplicate criterion name \"d\" (first at line 12) (c.yaml:13)");
  EXPECT_HAS(errorOf(crit("{name: a.b, mass: \"> 1 g\"}")), "may not contain commas, quotes, dots or line breaks");
  EXPECT_HAS(errorOf(caseWith("    criteria: {name: d}\n")), "targets[0].criteria: expected a list of criteria");
}

TEST(CriteriaCaseFile, StopWhenNamesACriterionOfItsTarget) {
  const std::string crit = "    criteria:\n      - {name: heavy, mass: \">= 10 g\"}\n";
  const std::string mc = "monte_carlo:\n  samples: 100\n  stop_when: {target: inlet, criterion: heavy, ci_halfwidth: 0.01}\n";
  const Case c = parseCase(caseWith(crit, "si", mc), "c.yaml");
  EXPECT_EQ(c.monte_carlo->stop_when->criterion, "heavy");
  std::string bad = mc;
  bad.replace(bad.find("heavy"), 5, "light");
  const std::string e = errorOf(caseWith(crit, "si", bad));
  EXPECT_HAS(e, "monte_carlo.stop_when.criterion: target \"inlet\" has no criterion named \"light\" (its criteria: heavy) (c.yaml:15)");
  EXPECT_HAS(errorOf(caseWith("", "si", mc)), "(it has no criteria)");
}

// ---- evaluation and margins ----------------------------------------------------------------

SampleResult resultWith(double mass, Vec3 v, bool hit = true) {
  SampleResult r;
  r.status = kernel::Status::Crossed;
  r.mass = mass;
  r.velocity = v;
  r.kinetic_energy = 0.5 * mass * kernel::norm(v) * kernel::norm(v);
  r.hits = {static_cast<std::uint8_t>(hit ? 1 : 0)};
  return r;
}

CriterionSpec criterion(std::vector<CriterionCondition> conds) { return CriterionSpec{"c", std::move(conds), 0}; }

TEST(CriteriaEvaluation, QuantitiesOfTheStateAtTheTarget) {
  const SampleResult r = resultWith(0.5, {3, 4, 12});  // |v| = 13 m/s
  EXPECT_DOUBLE_EQ(criterionValue(CriterionQuantity::Speed, r), 13.0);
  EXPECT_DOUBLE_EQ(criterionValue(CriterionQuantity::Momentum, r), 6.5);
  EXPECT_DOUBLE_EQ(criterionValue(CriterionQuantity::KineticEnergy, r), 42.25);
  EXPECT_DOUBLE_EQ(criterionValue(CriterionQuantity::Mass, r), 0.5);
}

TEST(CriteriaEvaluation, MarginIsTheLargestNormalisedViolation) {
  using Q = CriterionQuantity;
  using O = CriterionOp;
  const CriterionSpec ke = criterion({{Q::KineticEnergy, O::Ge, 40}});
  // KE = 30 J: (40 - 30) / 40 = 0.25; 50 J: -0.25.
  const SampleResult r30 = resultWith(0.6, {10, 0, 0}), r50 = resultWith(1.0, {10, 0, 0});
  EXPECT_DOUBLE_EQ(criterionMargin(ke, r30), 0.25);
  EXPECT_FALSE(criterionHolds(ke, r30));
  EXPECT_DOUBLE_EQ(criterionMargin(ke, r50), -0.25);
  EXPECT_TRUE(criterionHolds(ke, r50));
  // AND: the worst condition decides; <= conditions measure (x - a) / a.
  const CriterionSpec both = criterion({{Q::KineticEnergy, O::Ge, 40}, {Q::Mass, O::Le, 0.8}});
  EXPECT_DOUBLE_EQ(criterionMargin(both, r50), 0.25);  // mass 1.0 > 0.8: (1 - 0.8) / 0.8
  EXPECT_FALSE(criterionHolds(both, r50));
  const SampleResult r45 = resultWith(0.9, {10, 0, 0});  // 45 J, 0.9 kg
  EXPECT_NEAR(criterionMargin(both, r45), 0.125, 1e-15);  // mass (0.9 - 0.8) / 0.8 beats (40 - 45) / 40
  // On the boundary: 0, met by >= and <=, not by > and <.
  const SampleResult r40 = resultWith(0.8, {10, 0, 0});
  for (const auto& [op, holds] : {std::pair{O::Ge, true}, std::pair{O::Gt, false}, std::pair{O::Le, true}, std::pair{O::Lt, false}}) {
    const CriterionSpec c = criterion({{Q::KineticEnergy, op, 40}});
    EXPECT_EQ(criterionMargin(c, r40), 0.0);
    EXPECT_EQ(criterionHolds(c, r40), holds);
  }
  // A zero threshold scales by 1 SI unit; a non-finite quantity never meets it (+inf).
  EXPECT_DOUBLE_EQ(criterionMargin(criterion({{Q::Speed, O::Lt, 0}}), r40), 10.0);
  SampleResult bad = r40;
  bad.mass = bad.kinetic_energy = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(criterionMargin(ke, bad), std::numeric_limits<double>::infinity());
  EXPECT_FALSE(criterionHolds(criterion({{Q::KineticEnergy, O::Le, 40}}), bad));
  // The margin does not look at the hit; the flags do.
  const SampleResult miss = resultWith(1.0, {10, 0, 0}, false);
  EXPECT_DOUBLE_EQ(criterionMargin(ke, miss), -0.25);
  TargetSpec t;
  t.name = "inlet";
  t.criteria = {ke, both};
  t.criteria[1].name = "both";
  EXPECT_EQ(criterionFlags({t}, r50), (std::vector<std::uint8_t>{1, 0}));
  EXPECT_EQ(criterionFlags({t}, miss), (std::vector<std::uint8_t>{0, 0}));
  EXPECT_EQ(criterionColumnNames({t}), (std::vector<std::string>{"inlet.c", "inlet.both"}));
  const std::vector<TargetSpec> ts{t};
  EXPECT_EQ(findCriterion(ts, "inlet", "both"), &ts[0].criteria[1]);
  EXPECT_EQ(findCriterion(ts, "inlet", "none"), nullptr);
  EXPECT_EQ(findCriterion(ts, "other", "both"), nullptr);

}

// Many results whose hits, masses and speeds follow a fixed pattern (repeated values included).
std::vector<SampleResult> patternResults(int n) {
  std::vector<SampleResult> out;
  for (int i = 0; i < n; ++i) {
    SampleResult r = resultWith(0.05 + 0.01 * (i * 7 % 31), {10.0 + (i * 13 % 17), 0, 0}, i % 3 != 0);
    r.sample = i;
    out.push_back(r);
  }
  return out;
}

TEST(CriteriaTally, CountsAndWilsonIntervalsMatchADirectCount) {
  TargetSpec t;
  t.name = "inlet";
  t.criteria = {criterion({{CriterionQuantity::KineticEnergy, CriterionOp::Ge, 20}, {CriterionQuantity::Mass, CriterionOp::Gt, 0.2}})};
  const std::vector<SampleResult> rs = patternResults(997);
  CampaignTally tally({t});
  std::int64_t hits = 0, count = 0;
  for (const SampleResult& r : rs) {
    tally.add(r);  // r.criteria empty: the tally judges the criterion itself
    hits += r.hits[0];
    count += r.hits[0] && r.kinetic_energy >= 20 && r.mass > 0.2;
  }
  ASSERT_EQ(tally.criteria().size(), 1u);
  const CriterionTally& ct = tally.criteria()[0];
  EXPECT_EQ(ct.n, 997);
  EXPECT_EQ(ct.hits, hits);
  EXPECT_EQ(ct.count, count);
  ASSERT_GT(count, 50);
  ASSERT_LT(count, hits);
  EXPECT_DOUBLE_EQ(ct.probability(), double(count) / 997);
  EXPECT_DOUBLE_EQ(ct.conditional(), double(count) / double(hits));
  // Wilson score interval, closed form: (p + z^2/2n +- z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n).
  auto wilson = [](double k, double n) {
    const double z = 1.959963984540054, p = k / n, d = 1 + z * z / n;
    const double mid = (p + z * z / (2 * n)) / d, half = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d;
    return std::pair{mid - half, mid + half};
  };
  const auto [lo, hi] = wilson(double(count), 997);
  EXPECT_NEAR(ct.ci95().lo, lo, 1e-14);
  EXPECT_NEAR(ct.ci95().hi, hi, 1e-14);
  const auto [clo, chi] = wilson(double(count), double(hits));
  EXPECT_NEAR(ct.conditionalCi95().lo, clo, 1e-14);
  EXPECT_NEAR(ct.conditionalCi95().hi, chi, 1e-14);
  // Flags given with the rows are taken as they are; merging two halves gives the whole.
  CampaignTally a({t}), b({t});
  for (std::size_t i = 0; i < rs.size(); ++i) {
    SampleResult r = rs[i];
    r.criteria = criterionFlags({t}, r);
    (i < 400 ? a : b).add(r);
  }
  a.merge(b);
  EXPECT_EQ(a.criteria()[0].count, count);
  EXPECT_EQ(a.criteria()[0].hits, hits);
  EXPECT_EQ(a.criteria()[0].n, 997);
  // A case without criteria has no criterion tallies.
  TargetSpec plain;
  plain.name = "inlet";
  EXPECT_TRUE(CampaignTally({plain}).criteria().empty());
}

TEST(CriteriaExceedance, CurveMatchesADirectCountAndIsMonotone) {
  const std::vector<SampleResult> rs = patternResults(500);
  for (const CriterionQuantity q : {CriterionQuantity::KineticEnergy, CriterionQuantity::Mass}) {
    const std::vector<ExceedancePoint> curve = exceedanceCurve(q, 0, rs);
    ASSERT_GT(curve.size(), 10u);
    std::int64_t hits = 0;
    for (const SampleResult& r : rs) hits += r.hits[0];
    for (std::size_t k = 0; k < curve.size(); ++k) {
      std::int64_t direct = 0;
      bool seen = false;
      for (const SampleResult& r : rs) {
        direct += r.hits[0] && criterionValue(q, r) > curve[k].x;
        seen = seen || (r.hits[0] && criterionValue(q, r) == curve[k].x);
      }
      EXPECT_TRUE(seen) << "x is a value of a hit";
      EXPECT_EQ(curve[k].exceed_hits, direct) << k;
      if (k > 0) {
        EXPECT_GT(curve[k].x, curve[k - 1].x);
        EXPECT_LT(curve[k].exceed_hits, curve[k - 1].exceed_hits);
      }
    }
    EXPECT_EQ(curve.back().exceed_hits, 0);
    EXPECT_LT(curve.front().exceed_hits, hits);  // strictly above the smallest value
  }
  // exceedance.csv: P(X > x | hit) P(hit) = P(X > x and hit), row by row.
  Case c;
  TargetSpec t;
  t.name = "inlet";
  t.criteria = {criterion({{CriterionQuantity::Mass, CriterionOp::Ge, 0.1}})};
  c.targets = {t};
  ASSERT_TRUE(writesExceedance(c));
  const std::string csv = exceedanceCsv(c, rs);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "target,quantity,x,exceed_hits,p_exceed_and_hit,p_exceed_given_hit");
  std::int64_t hits = 0;
  for (const SampleResult& r : rs) hits += r.hits[0];
  const double p_hit = double(hits) / double(rs.size());
  std::size_t rows = 0, pos = csv.find('\n') + 1;
  while (pos < csv.size()) {
    const std::string line = csv.substr(pos, csv.find('\n', pos) - pos);
    pos += line.size() + 1;
    ++rows;
    std::vector<std::string> f;
    for (std::size_t a = 0, b; a <= line.size(); a = b + 1) {
      b = std::min(line.find(',', a), line.size());
      f.push_back(line.substr(a, b - a));
    }
    ASSERT_EQ(f.size(), 6u) << line;
    const double joint = std::stod(f[4]), given = std::stod(f[5]);
    EXPECT_DOUBLE_EQ(joint, std::stod(f[3]) / double(rs.size()));
    EXPECT_NEAR(given * p_hit, joint, 1e-15);
  }
  EXPECT_EQ(rows, exceedanceCurve(CriterionQuantity::KineticEnergy, 0, rs).size() +
                      exceedanceCurve(CriterionQuantity::Mass, 0, rs).size());
  EXPECT_EQ(exceedanceCsv(c, rs), csv);  // deterministic
  t.criteria.clear();
  c.targets = {t};
  EXPECT_FALSE(writesExceedance(c));
}

TEST(CriteriaSamplesCsv, CriterionColumnsFollowTheTargetsAndReadBack) {
  const fs::path dir = fs::temp_directory_path() / ("icetraj_criteria_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  TargetSpec t;
  t.name = "inlet";
  t.criteria = {criterion({{CriterionQuantity::Mass, CriterionOp::Ge, 0.2}})};
  t.criteria[0].name = "heavy";
  std::vector<SampleResult> rs = patternResults(20);
  for (SampleResult& r : rs) r.criteria = criterionFlags({t}, r);
  const std::vector<std::string> cols = criterionColumnNames({t});
  {
    SamplesCsvWriter w(dir / "samples.csv", {}, {"inlet"}, SamplesCsvWriter::Mode::Truncate, cols);
    w.write(std::span<const SampleResult>(rs));
    SampleResult wrong = patternResults(21)[20];  // no criterion flags: refused
    EXPECT_THROW(w.write(wrong), Error);
    w.close();
  }
  EXPECT_EQ(samplesCsvHeader({}, {"inlet"}, cols),
            "sample,status,t,x,y,z,u,v,w,speed_rel,kinetic_energy,mass,inlet,inlet.heavy,reason");
  const std::vector<SampleResult> back = readSamplesCsv(dir / "samples.csv", {}, {"inlet"}, cols);
  ASSERT_EQ(back.size(), rs.size());
  for (std::size_t i = 0; i < rs.size(); ++i) {
    EXPECT_EQ(back[i].criteria, rs[i].criteria);
    EXPECT_EQ(samplesCsvRow(back[i]), samplesCsvRow(rs[i]));
  }
  EXPECT_THROW(readSamplesCsv(dir / "samples.csv", {}, {"inlet"}), Error);  // the header has the column
  fs::remove_all(dir);
}

}  // namespace
}  // namespace icetraj::io
