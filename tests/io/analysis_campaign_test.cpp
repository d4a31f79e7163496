// The analyses run as campaigns (io/campaign/analysis_campaign.cpp, subset_campaign.cpp):
// monte_carlo.sensitivity: sobol on a case whose crossing point is linear in its inputs (its
// indices are the variance shares), and monte_carlo.method: subset_simulation against plain
// Monte Carlo where the latter is affordable (P about 3e-3), in uniform air, and against the
// analytic tail of a vacuum flight with normal inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "io/campaign/campaign.hpp"
#include "io/case/case_file.hpp"
#include "io/common/detail/json.hpp"
#include "kernel/error.hpp"
#include "vacuum_subset_case.hpp"

namespace icetraj::io {
namespace {

CampaignOptions inMemory(int threads = 2) {
  CampaignOptions o;
  o.quiet = true;
  o.write_outputs = false;
  o.summary_in_memory = true;
  o.threads = threads;
  return o;
}

// Vacuum, no gravity: the plate flies straight, y at the plane x = 10 m is y0 + vy T with
// T = 10 m / 100 m/s = 0.1 s. y0 ~ U(0, 1) m (variance 1/12) and vy ~ U(-10, 10) m/s (T vy has
// variance 4/12): S = ST = 0.2 and 0.8; the thickness changes nothing (S = ST = 0).
const char* kLinearCase = R"(schema: 1
model: 3dof
flowfield: {type: uniform, velocity: [0, 0, 0]}
gravity: [0, 0, 0]
fragment: {shape: square_plate, length: 0.1 m, thickness: 0.02 m}
aero: {model: none}
release: {position: [0, 0, 0], velocity: [100 m/s, 0, 0]}
integration: {dt: 1e-3 s, t_max: 1 s}
stop: {plane: {axis: x, at: 10 m}}
targets:
  - name: low
    circle: {center: [10 m, 0, 0], diameter: 1 m}
monte_carlo:
  samples: 2048
  sampling: sobol
  sensitivity: sobol
  vary:
    release.position[1]: {uniform: [0 m, 1 m]}
    release.velocity[1]: {uniform: [-10 m/s, 10 m/s]}
    fragment.thickness: {uniform: [0.01 m, 0.03 m]}
output: {trajectories: 0}
)";

TEST(SensitivityCampaign, LinearCrossingGivesTheVarianceShares) {
  const CampaignResult r = runCampaign(parseCase(kLinearCase, "linear.yaml"), inMemory());
  ASSERT_EQ(r.samples.size(), 2048u * 5u);
  const Json s = Json::parse(r.summary_json).at("sensitivity");
  EXPECT_EQ(s.at("base_rows"), 2048);
  const Json* y = nullptr;
  for (const Json& o : s.at("outputs"))
    if (o.at("name") == "crossing_e1") y = &o;
  ASSERT_NE(y, nullptr);
  const Json& ix = y->at("indices");
  EXPECT_NEAR(ix.at("release.position[1]").at("S").get<double>(), 0.2, 0.01);
  EXPECT_NEAR(ix.at("release.position[1]").at("ST").get<double>(), 0.2, 0.01);
  EXPECT_NEAR(ix.at("release.velocity[1]").at("S").get<double>(), 0.8, 0.01);
  EXPECT_NEAR(ix.at("release.velocity[1]").at("ST").get<double>(), 0.8, 0.01);
  EXPECT_NEAR(ix.at("fragment.thickness").at("S").get<double>(), 0, 0.01);
  EXPECT_NEAR(ix.at("fragment.thickness").at("ST").get<double>(), 0, 1e-9);
  EXPECT_NEAR(y->at("variance").get<double>(), 5.0 / 12, 0.02 * 5 / 12);
  // The same rows and indices whatever the thread count.
  const CampaignResult one = runCampaign(parseCase(kLinearCase, "linear.yaml"), inMemory(1));
  EXPECT_EQ(Json::parse(one.summary_json).at("sensitivity"), s);
}

TEST(SensitivityCampaign, FewerThanTwoInputsIsRefusedNamingTheLine) {
  std::string text = kLinearCase;
  text.erase(text.find("    release.velocity[1]"), text.find("    fragment.thickness") - text.find("    release.velocity[1]"));
  text.erase(text.find("    fragment.thickness"));
  try {
    runCampaign(parseCase(text, "one.yaml"), inMemory());
    FAIL() << "not refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("monte_carlo.sensitivity"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("one.yaml:16"), std::string::npos) << e.what();
  }
}

// The Table 3 square plate in 220 kt uniform air (cases/uniform_2d_square_mc.yaml) with the inlet
// moved up into the footprint's tail: P about 3e-3.
std::string rareCase(const std::string& method) {
  return std::string(R"(schema: 1
units: us
model: 3dof
atmosphere: {pressure_altitude: 15000 ft, temperature: -9 degC}
flowfield: {type: uniform, velocity: [220 kt, 0, 0]}
gravity: [0, -32.174, 0]
fragment: {shape: square_plate, length: 5.13 in, thickness: 1.44 in, density: 1.7793 slug/ft^3}
aero: {model: flat_plate_empirical, damping: 0.0166 lbf*ft*s}
release: {position: [-0.3 ft, 0.4 ft, 0], orientation: 145.63 deg}
integration: {dt: 1e-3 s, t_max: 5 s}
stop: {plane: {axis: x, at: 15 ft}}
targets:
  - name: inlet
    circle: {center: [15 ft, 1.28 m, 0], diameter: 0.44 m}
monte_carlo:
  samples: 40000
)") + method + R"(
  vary:
    fragment.length:     {uniform: [0.2 ft, 0.5 ft]}
    fragment.thickness:  {uniform: [0.08 ft, 0.16 ft]}
    release.orientation: {uniform: [90 deg, 180 deg]}
    aero.lift_factor:    {uniform: [0.9, 1.1]}
    aero.drag_factor:    {uniform: [0.9, 1.1]}
  damping_scaling: {reference_length: 0.428 ft, exponent: 2}
output: {trajectories: 0}
)";
}

TEST(SubsetCampaign, AgreesWithPlainMonteCarloWithinTheirIntervals) {
  const CampaignResult mc = runCampaign(parseCase(rareCase(""), "mc.yaml"), inMemory());
  std::int64_t hits = 0;
  for (const SampleResult& s : mc.samples) hits += s.hits[0];
  const double p_mc = double(hits) / double(mc.samples.size());
  const double sd_mc = std::sqrt(p_mc * (1 - p_mc) / double(mc.samples.size()));
  ASSERT_GT(hits, 50);
  for (const int seed : {1, 2, 3}) {
    const std::string method = "  seed: " + std::to_string(seed) +
                               "\n  method: subset_simulation\n  subset: {target: inlet, samples_per_level: 500}";
    const CampaignResult ss = runCampaign(parseCase(rareCase(method), "ss.yaml"), inMemory());
    ASSERT_TRUE(ss.subset);
    const double p = ss.subset->probability, sd = p * ss.subset->cov;
    std::printf("seed %d: subset P %.4g (CoV %.3f, %lld trajectories), plain P %.4g +- %.2g (%zu trajectories)\n", seed, p,
                ss.subset->cov, static_cast<long long>(ss.subset->trajectories), p_mc, sd_mc, mc.samples.size());
    EXPECT_LT(std::abs(p - p_mc), 1.96 * std::hypot(sd, sd_mc));
    EXPECT_LT(ss.subset->trajectories, 2500);
    EXPECT_EQ(ss.samples.size(), 500u);  // level 0's rows
    const Json j = Json::parse(ss.summary_json).at("subset_simulation");
    EXPECT_EQ(j.at("probability").get<double>(), p);
    EXPECT_TRUE(j.at("reached").get<bool>());
  }
}

TEST(SubsetCampaign, ALevelThatCannotReachThePlaneIsAnErrorNamingTheKey) {
  std::string text = rareCase("  method: subset_simulation\n  subset: {target: inlet, samples_per_level: 100}");
  text.replace(text.find("t_max: 5 s"), 10, "t_max: 0.05 s");  // every trajectory times out before the plane
  try {
    runCampaign(parseCase(text, "never.yaml"), inMemory());
    FAIL() << "not refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("monte_carlo.subset: at level 0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("never.yaml:18"), std::string::npos) << e.what();
  }
}

TEST(SubsetCampaign, SameResultWhateverThreadsAndBatchSize) {
  const std::string method = "  method: subset_simulation\n  subset: {target: inlet, samples_per_level: 200}";
  CampaignOptions a = inMemory(1), b = inMemory(2);
  b.batch_size = 13;
  const CampaignResult x = runCampaign(parseCase(rareCase(method), "ss.yaml"), a);
  const CampaignResult y = runCampaign(parseCase(rareCase(method), "ss.yaml"), b);
  EXPECT_EQ(x.subset->probability, y.subset->probability);
  EXPECT_EQ(Json::parse(x.summary_json).at("subset_simulation"), Json::parse(y.summary_json).at("subset_simulation"));
}

// Vacuum, no gravity, normal inputs: y at the plane is y0 + vy T with T = 0.5 s, y0 ~ N(0, 0.5 m)
// and vy ~ N(0, 1 m/s), so y ~ N(0, sqrt(0.5) m) and P(y >= 2.5 m) = Phi(-2.5 / sqrt(0.5)) =
// 2.03e-4: the inverse-CDF mapping and the target distance through the whole campaign.
TEST(SubsetCampaign, VacuumFlightGivesTheNormalTail) {
  const double exact = 0.5 * std::erfc(2.5 / std::sqrt(0.5) / std::sqrt(2.0));
  constexpr int kSeeds = 8;
  double sum = 0, sum2 = 0, cov = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const std::string text = vacuumSubsetCase(seed, 1000, false);
    const CampaignResult r = runCampaign(parseCase(text, "vacuum.yaml"), inMemory());
    ASSERT_TRUE(r.subset);
    sum += r.subset->probability;
    sum2 += r.subset->probability * r.subset->probability;
    cov += r.subset->cov / kSeeds;
  }
  const double mean = sum / kSeeds, sd = std::sqrt((sum2 - kSeeds * mean * mean) / (kSeeds - 1));
  std::printf("vacuum: P %.4g, mean of %d seeds %.4g, observed CoV %.3f, reported %.3f\n", exact, kSeeds, mean, sd / mean, cov);
  EXPECT_NEAR(mean / exact, 1, 3 * cov / std::sqrt(double(kSeeds)) + 0.05);
  EXPECT_LT(sd / mean, 2.5 * cov);
}

// A criterion in both analyses. Sobol: its indicator is one more output. Subset simulation: the
// vacuum flight above with the event "y >= 2.5 m and speed >= 20.1556 m/s" (|vy| >= 2.5 m/s, as
// the speed is sqrt(20^2 + vy^2)), whose probability is the integral over vy of
// phi(vy) Phi((0.5 vy - 2.5) / 0.5) for |vy| >= 2.5 (1.21e-4): the limit state max(distance /
// radius, criterion margin) through the whole campaign.
TEST(SensitivityCampaign, ACriterionIsOneMoreOutput) {
  std::string text = kLinearCase;
  const std::string circle = "    circle: {center: [10 m, 0, 0], diameter: 1 m}";
  text.replace(text.find(circle), circle.size(), circle + "\n    criteria: [{name: fast, speed: \">= 100.2 m/s\"}]");
  const CampaignResult r = runCampaign(parseCase(text, "linear.yaml"), inMemory());
  const Json s = Json::parse(r.summary_json).at("sensitivity");
  const Json* fast = nullptr;
  for (const Json& o : s.at("outputs"))
    if (o.at("name") == "low.fast") fast = &o;
  ASSERT_NE(fast, nullptr) << s.dump();
  // The speed depends on vy alone: the thickness and y0 enter only through the hit.
  const Json& ix = fast->at("indices");
  EXPECT_GT(ix.at("release.velocity[1]").at("ST").get<double>(), 0.5);
  EXPECT_NEAR(ix.at("fragment.thickness").at("ST").get<double>(), 0, 1e-9);
}

TEST(SubsetCampaign, ACriterionNarrowsTheEventAsTheAnalyticTailSays) {
  double exact = 0;  // midpoint rule over vy in [2.5, 10] and [-10, -2.5]
  const auto Phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  for (int k = 0; k < 20000; ++k) {
    const double vy = 2.5 + (k + 0.5) * 7.5 / 20000;
    for (const double v : {vy, -vy})
      exact += 7.5 / 20000 * std::exp(-0.5 * v * v) / std::sqrt(2 * M_PI) * Phi((0.5 * v - 2.5) / 0.5);
  }
  constexpr int kSeeds = 6;
  double sum = 0, cov = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const std::string text = vacuumSubsetCase(seed, 1000, true);
    const CampaignResult r = runCampaign(parseCase(text, "vacuum_fast.yaml"), inMemory());
    ASSERT_TRUE(r.subset);
    sum += r.subset->probability;
    cov += r.subset->cov / kSeeds;
  }
  const double mean = sum / kSeeds;
  std::printf("vacuum and fast: P %.4g, mean of %d seeds %.4g, reported CoV %.3f\n", exact, kSeeds, mean, cov);
  EXPECT_NEAR(mean / exact, 1, 3 * cov / std::sqrt(double(kSeeds)) + 0.1);
}

}  // namespace
}  // namespace icetraj::io
