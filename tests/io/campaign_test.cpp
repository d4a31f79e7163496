// The campaign driver (io/campaign/campaign.hpp): determinism over threads and batch sizes, the thesis'
// section 6.1.1 and 6.2.1.1 behaviour from the shipped cases, Monte Carlo statistics against
// closed forms, the eq 6.1 damping scaling, and a failing lane that leaves the others alone.
#include "io/campaign/campaign.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <thread>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "io/case/case_file.hpp"
#include "io/common/detail/json.hpp"
#include "io/results/impact_tally.hpp"
#include "io/readers/mesh_readers.hpp"
#include "io/outputs/write_vtu.hpp"
#include "mesh/block_mesh.hpp"
#include "mesh/mesh.hpp"
#include "mesh/mesh_flow.hpp"
#include "io/outputs/outputs.hpp"
#include "io/campaign/sampling.hpp"
#include "io/results/tally.hpp"
#include "vacuum_subset_case.hpp"
#include "kernel/batch.hpp"
#include "kernel/flowfield.hpp"
#include "kernel/integrator.hpp"
#include "kernel/vec3.hpp"

namespace ik = icetraj::kernel;

namespace icetraj::io {
namespace {

namespace fs = std::filesystem;
constexpr double kFt = 0.3048;

CampaignOptions memoryOnly(int threads = 1, std::size_t batch = 512) {
  CampaignOptions o;
  o.threads = threads;
  o.batch_size = batch;
  o.quiet = true;
  o.write_outputs = false;
  o.plots = false;
  return o;
}

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("icetraj_campaign_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  EXPECT_TRUE(in.good()) << p;
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Field-by-field, bitwise (doubles compared with ==) equality of two sample results.
::testing::AssertionResult sameSample(const SampleResult& a, const SampleResult& b) {
  auto fail = [&](const char* what) {
    return ::testing::AssertionFailure() << "sample " << a.sample << " differs in " << what;
  };
  if (a.sample != b.sample) return fail("sample");
  if (a.varied != b.varied) return fail("varied");
  if (a.status != b.status) return fail("status");
  if (!(a.t == b.t)) return fail("t");
  if (a.position != b.position) return fail("position");
  if (a.velocity != b.velocity) return fail("velocity");
  if (!(a.speed_rel == b.speed_rel)) return fail("speed_rel");
  if (!(a.kinetic_energy == b.kinetic_energy)) return fail("kinetic_energy");
  if (!(a.mass == b.mass)) return fail("mass");
  if (a.hits != b.hits) return fail("hits");
  if (a.criteria != b.criteria) return fail("criteria");
  if (a.reason != b.reason) return fail("reason");
  return ::testing::AssertionSuccess();
}

// The thesis' 2D square-plate Monte Carlo (section 6.1.3.1, Table 3), 400 samples.
const char* const kSquareMc = R"yaml(name: square plate Monte Carlo, 2D uniform flow
units: us
model: 3dof
atmosphere: {pressure_altitude: 15000 ft, temperature: -9 degC}
flowfield: {type: uniform, velocity: [220 kt, 0, 0]}
gravity: [0, -32.174, 0]
fragment: {shape: square_plate, length: 5.13 in, thickness: 1.44 in, density: 1.7793 slug/ft^3}
aero: {model: flat_plate_empirical, damping: 0.0166 lbf*ft*s}
release:
  position: [-0.3 ft, 0.4 ft, 0]
  orientation: 145.63 deg
integration: {dt: 1e-4 s, t_max: 5 s}
stop:
  plane: {axis: x, at: 15 ft}
targets:
  - name: engine_inlet
    circle: {center: [15 ft, 3.5 ft, 0], diameter: 2.5 ft}
monte_carlo:
  samples: 400
  seed: 7
  vary:
    fragment.length:      {uniform: [0.2 ft, 0.5 ft]}
    fragment.thickness:   {uniform: [0.08 ft, 0.16 ft]}
    release.orientation:  {uniform: [0 deg, 90 deg]}
    aero.lift_factor:     {uniform: [0.9, 1.1]}
    aero.drag_factor:     {uniform: [0.9, 1.1]}
  damping_scaling: {reference_length: 0.428 ft, exponent: 2}
output:
  dir: out/never_written
  trajectories: 3
  footprint_bins: 0.25 ft
  plots: false
)yaml";

}  // namespace

// ---- determinism ----------------------------------------------------------------------------

TEST(CampaignDeterminism, SameSeedSameResultsWhateverThreadsAndBatchSize) {
  const Case c = parseCase(kSquareMc, "test.yaml");
  const CampaignResult ref = runCampaign(c, memoryOnly(1, 64));
  ASSERT_EQ(ref.samples.size(), 400u);
  int crossed = 0, hits = 0;
  double ylo = 1e9, yhi = -1e9, ysum = 0;
  for (const auto& r : ref.samples) {
    crossed += r.status == ik::Status::Crossed;
    hits += r.hits.at(0);
    if (r.status != ik::Status::Crossed) continue;
    ylo = std::min(ylo, r.position[1] / kFt);
    yhi = std::max(yhi, r.position[1] / kFt);
    ysum += r.position[1] / kFt;
  }
  std::printf("square plate MC: %d/400 crossed, %d hit the inlet; y at 15 ft from %.2f to %.2f ft, mean %.2f ft\n",
              crossed, hits, ylo, yhi, ysum / std::max(crossed, 1));
  EXPECT_GT(crossed, 300);  // a meaningful comparison: most samples reach the plane
  struct Config {
    int threads;
    std::size_t batch;
  };
  for (const Config cf : {Config{2, 64}, Config{1, 1024}, Config{2, 1024}, Config{2, 7}}) {
    const CampaignResult r = runCampaign(c, memoryOnly(cf.threads, cf.batch));
    ASSERT_EQ(r.samples.size(), ref.samples.size());
    EXPECT_EQ(r.threads, cf.threads);
    int bad = 0;
    for (std::size_t i = 0; i < r.samples.size(); ++i) {
      const auto same = sameSample(r.samples[i], ref.samples[i]);
      if (!same && ++bad <= 3) ADD_FAILURE() << same.message() << " (threads " << cf.threads << ", batch " << cf.batch << ")";
    }
    EXPECT_EQ(bad, 0) << "threads " << cf.threads << ", batch " << cf.batch;
    ASSERT_EQ(r.trajectories.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
      ASSERT_EQ(r.trajectories[k].points.size(), ref.trajectories[k].points.size());
      for (std::size_t j = 0; j < r.trajectories[k].points.size(); ++j) {
        const auto &p = r.trajectories[k].points[j], &q = ref.trajectories[k].points[j];
        ASSERT_TRUE(p.t == q.t && p.position == q.position && p.velocity == q.velocity && p.delta == q.delta &&
                    p.alpha == q.alpha)
            << "trajectory " << k << " point " << j;
      }
    }
  }
  // A different seed gives different samples (the comparison above is not vacuous).
  CampaignOptions other = memoryOnly(1, 64);
  other.seed = 8;
  const CampaignResult r8 = runCampaign(c, other);
  EXPECT_NE(r8.samples[0].varied, ref.samples[0].varied);
}

TEST(CampaignDeterminism, SamplesCsvByteIdentical) {
  const Case c = parseCase(kSquareMc, "test.yaml");
  const fs::path a = freshDir("det_a"), b = freshDir("det_b");
  CampaignOptions oa = memoryOnly(1, 64), ob = memoryOnly(2, 1024);
  oa.write_outputs = ob.write_outputs = true;
  oa.out_dir = a.string();
  ob.out_dir = b.string();
  runCampaign(c, oa);
  runCampaign(c, ob);
  const std::string sa = slurp(a / "samples.csv"), sb = slurp(b / "samples.csv");
  EXPECT_EQ(std::count(sa.begin(), sa.end(), '\n'), 401);  // header + one row per sample
  EXPECT_TRUE(sa == sb) << "samples.csv differs between threads 1 / batch 64 and threads 2 / batch 1024";
  EXPECT_TRUE(slurp(a / "footprint.csv") == slurp(b / "footprint.csv"));
  for (int k = 0; k < 3; ++k) {
    const std::string f = "trajectories/sample_" + std::to_string(k) + ".csv";
    EXPECT_TRUE(slurp(a / f) == slurp(b / f)) << f;
  }
  fs::remove_all(a.parent_path());
}

// The same in a 2D mesh flowfield, whose lanes share the vectors of the lane cache and whose
// tumbling 3-DOF plates switch aerodynamic pieces (the lane-by-lane searches): every sample the
// same bits whatever the threads and the lanes per thread.
TEST(CampaignDeterminism, InA2DMeshWhateverThreadsAndBatchSize) {
  const fs::path dir = freshDir("det_mesh2d");
  mesh::RawMesh raw = mesh::planarMesh(40, 40, {-1, -1, 0}, {3, 1, 0}, 0.15, 3);
  const double a[3] = {60, 0, 0};
  const double G[3][3] = {{2, -3, 0}, {4, 1, 0}, {0, 0, 0}};
  mesh::addLinearField(raw, "U", 3, a, G, false);
  writeVtu((dir / "field.vtu").string(), raw);
  const std::string text = "units: si\nmodel: 3dof\nflowfield: {type: mesh, file: " + (dir / "field.vtu").string() +
                           R"yaml(, outside: stop}
gravity: [0, -9.80665, 0]
fragment: {shape: square_plate, length: 0.05, thickness: 0.005}
aero: {model: flat_plate_empirical, damping: 0.001}
release: {position: [0, 0, 0], orientation: 30 deg}
integration: {dt: 1e-4, t_max: 0.2}
stop: {plane: {axis: x, at: 2.5}}
targets: [{name: strip, circle: {center: [2.5, 0, 0], diameter: 0.4}}]
monte_carlo:
  samples: 300
  seed: 3
  vary:
    release.orientation: {uniform: [0 deg, 180 deg]}
    release.position[1]: {uniform: [-0.3, 0.3]}
output: {trajectories: 0, plots: false, dir: )yaml" + (dir / "out").string() + "}\n";
  const Case c = parseCase(text, (dir / "case.yaml").string());
  const CampaignResult ref = runCampaign(c, memoryOnly(1, 16));
  ASSERT_EQ(ref.samples.size(), 300u);
  int crossed = 0;
  for (const auto& r : ref.samples) crossed += r.status == ik::Status::Crossed;
  EXPECT_GT(crossed, 200);  // a meaningful comparison: most samples reach the plane
  for (const auto& cf : {std::pair<int, std::size_t>{2, 16}, {2, 1024}, {1, 7}}) {
    const CampaignResult r = runCampaign(c, memoryOnly(cf.first, cf.second));
    ASSERT_EQ(r.samples.size(), ref.samples.size());
    int bad = 0;
    for (std::size_t i = 0; i < r.samples.size(); ++i) {
      const auto same = sameSample(r.samples[i], ref.samples[i]);
      if (!same && ++bad <= 3) ADD_FAILURE() << same.message() << " (threads " << cf.first << ", batch " << cf.second << ")";
    }
    EXPECT_EQ(bad, 0);
  }
}

// ---- trajectories' memory ---------------------------------------------------------------------

// The recorded trajectories are kept in memory until the outputs: past their budget the campaign
// ends in an error naming output.trajectories (and the case), not in the machine running out of
// memory; within it (the default: a quarter of the machine's memory) it runs as before.
TEST(CampaignTrajectories, PastTheirMemoryBudgetTheCampaignStopsWithAnError) {
  std::string text = kSquareMc;
  const std::string from = "trajectories: 3", to = "trajectories: 40";
  text.replace(text.find(from), from.size(), to);
  const Case c = parseCase(text, "test.yaml");
  CampaignOptions o = memoryOnly(2, 64);
  o.trajectory_memory_limit = 1000.0 * sizeof(TrajectoryPoint);
  std::string msg = "(no error)";
  try {
    runCampaign(c, o);
  } catch (const InputError& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("output.trajectories: the 40 trajectories asked for hold"), std::string::npos) << msg;
  EXPECT_NE(msg.find("test.yaml"), std::string::npos) << msg;
  o.trajectory_memory_limit = 0;
  const CampaignResult r = runCampaign(c, o);
  ASSERT_EQ(r.trajectories.size(), 40u);
  std::size_t points = 0;
  for (const Trajectory& t : r.trajectories) points += t.points.size();
  EXPECT_GT(points, 2u * 4096u);  // (the budget is checked every 4096 points a thread records)
}

// ---- thesis behaviour -----------------------------------------------------------------------

namespace {
CampaignResult runShipped(const std::string& file) {
  const Case c = loadCase(std::string(ICETRAJ_SOURCE_DIR) + "/cases/" + file);
  return runCampaign(c, memoryOnly());
}
}  // namespace

TEST(CampaignThesis, DampedSquarePlateReachesInletNearTwoFeetBroadside) {
  // Section 6.1.1.1, Fig 6.3b: with Cdamp = 0.0166 lbf ft s the square plate is displaced by
  // about +2.0 ft at the engine inlet plane (x = 15 ft); section 6.1.1.2: after small
  // oscillations it settles at alpha = 90 deg and is driven by drag.
  const CampaignResult r = runShipped("uniform_2d_square.yaml");
  ASSERT_EQ(r.samples.size(), 1u);
  const SampleResult& s = r.samples[0];
  ASSERT_EQ(s.status, ik::Status::Crossed);
  EXPECT_NEAR(s.position[0], 15 * kFt, 1e-12);
  const double y_ft = s.position[1] / kFt;
  std::printf("damped square plate: y = %.4f ft at x = 15 ft, t = %.5f s, %.1f ft/s\n", y_ft, s.t,
              std::hypot(s.velocity[0], s.velocity[1]) / kFt);
  EXPECT_NEAR(y_ft, 2.0, 0.25);  // read off Fig 6.3b
  ASSERT_EQ(r.trajectories.size(), 1u);
  const auto& pts = r.trajectories[0].points;
  ASSERT_GT(pts.size(), 30u);
  EXPECT_EQ(pts.front().t, 0.0);
  EXPECT_EQ(pts.back().t, s.t);
  EXPECT_EQ(pts.back().position, s.position);
  double worst = 1;
  for (std::size_t k = 2 * pts.size() / 3; k < pts.size(); ++k) worst = std::min(worst, std::fabs(std::sin(pts[k].alpha)));
  std::printf("damped square plate: min |sin(alpha)| over the last third = %.5f (alpha %.2f deg at the inlet)\n", worst,
              pts.back().alpha * 180 / M_PI);
  EXPECT_GT(worst, 0.98);
  // It does start well away from broadside (delta 145.63 deg in still air: alpha 145.63 deg).
  EXPECT_LT(std::fabs(std::sin(pts.front().alpha)), 0.6);
}

TEST(CampaignThesis, UndampedSquarePlatePassesLowerThanDamped) {
  // Fig 6.4: without damping the plate oscillates freely, at times with lift toward the airfoil,
  // and passes lower (it strikes the airfoil in Fig 6.3a; there is no airfoil here).
  const CampaignResult d = runShipped("uniform_2d_square.yaml"), u = runShipped("uniform_2d_square_undamped.yaml");
  ASSERT_EQ(d.samples[0].status, ik::Status::Crossed);
  ASSERT_EQ(u.samples[0].status, ik::Status::Crossed);
  std::printf("square plate at x = 15 ft: damped y = %.4f ft, undamped y = %.4f ft\n", d.samples[0].position[1] / kFt,
              u.samples[0].position[1] / kFt);
  EXPECT_LT(u.samples[0].position[1], d.samples[0].position[1] - 0.25 * kFt);
  // Undamped, the plate keeps rotating: its angle of attack does not stay broadside.
  const auto& pts = u.trajectories.at(0).points;
  double least = 1;
  for (std::size_t k = 2 * pts.size() / 3; k < pts.size(); ++k) least = std::min(least, std::fabs(std::sin(pts[k].alpha)));
  std::printf("undamped square plate: min |sin(alpha)| over the last third = %.5f\n", least);
}

TEST(CampaignThesis, FuselageFourDofSquarePlate) {
  // Section 6.2.1.1, Fig 6.14: shed from the side of a fuselage (air along -x, gravity +z), the
  // damped square plate settles broadside and reaches the inlet plane 45 ft aft with a positive
  // y displacement, having fallen (z > 0).
  const CampaignResult r = runShipped("fuselage_4dof_square.yaml");
  ASSERT_EQ(r.samples.size(), 1u);
  const SampleResult& s = r.samples[0];
  ASSERT_EQ(s.status, ik::Status::Crossed);
  std::printf("fuselage 4-DOF square plate at x = %.4f ft: y = %.4f ft, z = %.4f ft, t = %.5f s\n", s.position[0] / kFt,
              s.position[1] / kFt, s.position[2] / kFt, s.t);
  EXPECT_NEAR(s.position[0], -45 * kFt, 1e-12);
  EXPECT_GT(s.position[2], 0.0);
  EXPECT_GT(s.position[1], 0.0);
  EXPECT_LT(s.velocity[0], 0.0);  // carried aft by the air
  // Free fall for the same time would drop g t^2 / 2: drag on Vz (eq 3.63) makes it less.
  EXPECT_LT(s.position[2], 0.5 * 32.174 * kFt * s.t * s.t);
  const auto& pts = r.trajectories.at(0).points;
  double worst = 1;
  for (std::size_t k = 2 * pts.size() / 3; k < pts.size(); ++k) worst = std::min(worst, std::fabs(std::sin(pts[k].alpha)));
  std::printf("fuselage 4-DOF square plate: min |sin(alpha)| over the last third = %.5f\n", worst);
  EXPECT_GT(worst, 0.95);  // broadside
}

// ---- Monte Carlo statistics -----------------------------------------------------------------

TEST(CampaignMonteCarlo, UniformReleaseHeightGivesAnalyticHitFraction) {
  // Vacuum, gravity only, released at 20 m/s along x from height y0 ~ U(0, 2 m): it crosses
  // x = 10 m at t = 0.5 s, at y = y0 - g t^2 / 2. The target segment y in [0, 0.6] m is hit
  // when y0 is in [drop, drop + 0.6]: probability 0.6 / 2 = 0.3.
  const std::string text = R"yaml(units: si
model: 3dof
flowfield: {type: uniform, velocity: [0, 0, 0]}
gravity: [0, -9.80665, 0]
fragment: {shape: square_plate, length: 0.1, thickness: 0.01}
aero: {model: none}
release: {position: [0, 0, 0], velocity: [20, 0, 0]}
integration: {dt: 1e-3, t_max: 2}
stop: {plane: {axis: x, at: 10}}
targets:
  - name: strip
    circle: {center: [10, 0.3, 0], diameter: 0.6}
monte_carlo:
  samples: 4000
  seed: 42
  vary:
    release.position[1]: {uniform: [0, 2]}
output: {trajectories: 0}
)yaml";
  const Case c = parseCase(text, "test.yaml");
  const CampaignResult r = runCampaign(c, memoryOnly(2, 256));
  ASSERT_EQ(r.samples.size(), 4000u);
  ASSERT_EQ(r.varied_keys, std::vector<std::string>{"release.position[1]"});
  const double drop = 0.5 * 9.80665 * 0.25;
  int hits = 0, low = 0;
  double sum = 0;
  for (const auto& s : r.samples) {
    ASSERT_EQ(s.status, ik::Status::Crossed);
    ASSERT_EQ(s.varied.size(), 1u);
    const double y0 = s.varied[0];
    ASSERT_GT(y0, 0.0);
    ASSERT_LT(y0, 2.0);
    sum += y0;
    low += y0 < 0.5;
    EXPECT_NEAR(s.t, 0.5, 1e-12);
    EXPECT_NEAR(s.position[1], y0 - drop, 1e-12);
    // the hit flag is the segment test on the crossing point
    const bool in = std::fabs(s.position[1] - 0.3) <= 0.3;
    EXPECT_EQ(s.hits.at(0), in ? 1 : 0) << "sample " << s.sample << " y " << s.position[1];
    hits += s.hits[0];
  }
  const double n = 4000, p = hits / n, se = std::sqrt(0.3 * 0.7 / n);
  std::printf("uniform release height: hit fraction %.4f (expected 0.3, se %.4f); mean y0 %.4f\n", p, se, sum / n);
  EXPECT_NEAR(p, 0.3, 4 * se);
  EXPECT_NEAR(sum / n, 1.0, 4 * (2 / std::sqrt(12.0)) / std::sqrt(n));
  EXPECT_NEAR(low / n, 0.25, 4 * std::sqrt(0.25 * 0.75 / n));
}

TEST(CampaignMonteCarlo, NormalDistributionMomentsAndHitFraction) {
  // Vacuum, no gravity: the crossing height is the release height y0 ~ N(0.5, 0.2). The
  // segment [0.5, 0.9] m is hit with probability Phi(2) - Phi(0).
  const std::string text = R"yaml(units: si
model: 4dof
flowfield: {type: uniform, velocity: [0, 0, 0]}
gravity: [0, 0, 0]
fragment: {shape: square_plate, length: 0.1, thickness: 0.01}
aero: {model: none}
release: {position: [0, 0, 0], velocity: [20, 0, 0]}
integration: {dt: 1e-3, t_max: 2}
stop: {plane: {axis: x, at: 10}}
targets:
  - name: strip
    rectangle: {center: [10, 0.7, 0], size: [0.4, 1]}
monte_carlo:
  samples: 5000
  seed: 3
  vary:
    release.position[1]: {normal: [0.5, 0.2]}
    aero.drag_factor: {normal: [1.0, 0.05]}
output: {trajectories: 0}
)yaml";
  const Case c = parseCase(text, "test.yaml");
  const CampaignResult r = runCampaign(c, memoryOnly(2, 512));
  ASSERT_EQ(r.samples.size(), 5000u);
  const double n = 5000;
  const double mean[2] = {0.5, 1.0}, sd[2] = {0.2, 0.05};
  for (int j = 0; j < 2; ++j) {
    double s1 = 0, s2 = 0;
    for (const auto& s : r.samples) s1 += s.varied.at(j);
    const double m = s1 / n;
    for (const auto& s : r.samples) s2 += (s.varied[j] - m) * (s.varied[j] - m);
    const double sdev = std::sqrt(s2 / (n - 1));
    std::printf("normal [%g, %g]: sample mean %.5f, sd %.5f\n", mean[j], sd[j], m, sdev);
    EXPECT_NEAR(m, mean[j], 3 * sd[j] / std::sqrt(n)) << r.varied_keys[j];
    EXPECT_NEAR(sdev, sd[j], 3 * sd[j] / std::sqrt(2 * n)) << r.varied_keys[j];
  }
  // The two keys are drawn from independent streams: their correlation is ~0.
  {
    double sxy = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
    for (const auto& s : r.samples) {
      const double x = s.varied[0], y = s.varied[1];
      sx += x, sy += y, sxy += x * y, sxx += x * x, syy += y * y;
    }
    const double cov = sxy / n - sx / n * sy / n;
    const double rho = cov / std::sqrt((sxx / n - sx / n * sx / n) * (syy / n - sy / n * sy / n));
    EXPECT_LT(std::fabs(rho), 4 / std::sqrt(n));
  }
  int hits = 0;
  for (const auto& s : r.samples) {
    ASSERT_EQ(s.status, ik::Status::Crossed);
    EXPECT_NEAR(s.position[1], s.varied[0], 1e-12);
    hits += s.hits.at(0);
  }
  const double pexp = normalCdf(2.0) - normalCdf(0.0), p = hits / n;
  std::printf("normal release height: hit fraction %.4f (expected %.4f)\n", p, pexp);
  EXPECT_NEAR(p, pexp, 4 * std::sqrt(pexp * (1 - pexp) / n));
}

// ---- eq 6.1 damping scaling -----------------------------------------------------------------

TEST(CampaignDampingScaling, DampingGrowsAsLengthSquared) {
  // Eq 6.1: Cdamp = 0.0166 (L / L0)^2 lbf ft s, L0 = 0.428 ft for the square plate.
  const Case c = parseCase(kSquareMc, "test.yaml");
  const CampaignSetup setup(c);
  const double cd0 = 0.0166 * 4.4482216152605 * kFt, L0 = 0.428 * kFt;
  ASSERT_NEAR(c.aero.damping[1], cd0, 1e-12 * cd0);
  Case work = setup.baseCase();
  std::vector<double> varied;
  ik::FragmentState s;
  ik::FragmentParams p;
  double lo = 1e9, hi = 0;
  for (std::int64_t i = 0; i < 200; ++i) {
    setup.drawSample(i, c.monte_carlo->seed, work, varied, s, p);
    const double L = varied.at(0);  // fragment.length
    ASSERT_EQ(work.fragment.length, L);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p.damping[k], cd0 * (L / L0) * (L / L0), 1e-12 * cd0) << "sample " << i;
    lo = std::min(lo, p.damping[1] / cd0);
    hi = std::max(hi, p.damping[1] / cd0);
    // the rest of the sample: a square plate of that size, the varied factors and orientation
    EXPECT_NEAR(p.area, L * L, 1e-15);
    EXPECT_EQ(p.lift_factor, varied.at(3));
    EXPECT_EQ(p.drag_factor, varied.at(4));
    EXPECT_EQ(s.delta, varied.at(2));
  }
  // L from 0.2 to 0.5 ft: Cdamp / Cdamp0 from (0.2/0.428)^2 = 0.22 to (0.5/0.428)^2 = 1.36
  EXPECT_LT(lo, 0.3);
  EXPECT_GT(hi, 1.2);
  // fragmentOf on a resolved case: L = L0 gives Cdamp0; 2 L0 gives 4 Cdamp0.
  Case one = c;
  one.fragment.length = L0;
  setup.fragmentOf(one, s, p);
  EXPECT_NEAR(p.damping[1], cd0, 1e-12 * cd0);
  one.fragment.length = 2 * L0;
  setup.fragmentOf(one, s, p);
  EXPECT_NEAR(p.damping[1], 4 * cd0, 1e-12 * cd0);
}

TEST(CampaignDampingScaling, ScaledRunEqualsRunWithScaledDamping) {
  // End to end: a 0.2 m plate with Cdamp0 = 0.01 N m s and damping_scaling L0 = 0.1 m flies
  // like the same plate with Cdamp = 0.04 N m s and no scaling, and not like Cdamp = 0.01.
  const std::string base = R"yaml(units: si
model: 3dof
atmosphere: {pressure_altitude: 4572}
flowfield: {type: uniform, velocity: [113.18, 0, 0]}
gravity: [0, -9.80665, 0]
fragment: {shape: square_plate, length: 0.2, thickness: 0.03}
release: {position: [-0.09, 0.12, 0], orientation: 145.63 deg}
integration: {dt: 1e-4, t_max: 5}
stop: {plane: {axis: x, at: 4.572}}
output: {trajectories: 0}
)yaml";
  const Case scaled = parseCase(base + "aero: {model: flat_plate_empirical, damping: 0.01}\n"
                                       "monte_carlo: {samples: 1, damping_scaling: {reference_length: 0.1, exponent: 2}}\n",
                                "test.yaml");
  const Case direct = parseCase(base + "aero: {model: flat_plate_empirical, damping: 0.04}\n", "test.yaml");
  const Case plain = parseCase(base + "aero: {model: flat_plate_empirical, damping: 0.01}\n", "test.yaml");
  const SampleResult a = runCampaign(scaled, memoryOnly()).samples.at(0);
  const SampleResult b = runCampaign(direct, memoryOnly()).samples.at(0);
  const SampleResult d = runCampaign(plain, memoryOnly()).samples.at(0);
  ASSERT_EQ(a.status, ik::Status::Crossed);
  ASSERT_EQ(b.status, ik::Status::Crossed);
  std::printf("damping scaling: y at plane %.6f m (scaled), %.6f m (4x damping), %.6f m (unscaled)\n", a.position[1],
              b.position[1], d.position[1]);
  EXPECT_NEAR(a.t, b.t, 1e-12);
  EXPECT_NEAR(a.position[1], b.position[1], 1e-9);
  EXPECT_GT(std::fabs(a.position[1] - d.position[1]), 1e-3);
}

// ---- a lane that fails (kernel level) -------------------------------------------------------

namespace {
const char* name(ik::Model m) { return m == ik::Model::Dof3 ? "3dof" : m == ik::Model::Dof4 ? "4dof" : "6dof"; }

ik::FragmentParams lumpParams() {
  ik::FragmentParams p;
  p.mass = 1.0;
  p.area = 0.01;
  p.chord = 0.1;
  p.inertia = {{{1e-3, 0, 0}, {0, 1e-3, 0}, {0, 0, 1e-3}}};
  return p;
}
}  // namespace

namespace {
/// Uniform air along +x, except NaN velocity above y = y_bad (as a broken flowfield would give).
class PoisonedFlow final : public ik::FlowField {
 public:
  PoisonedFlow(double u, double y_bad) : u_(u), y_bad_(y_bad) {}
  void sample(const ik::FlowQuery& q) const override {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t i = 0; i < q.n; ++i) {
      if (q.active && !q.active[i]) continue;
      const bool bad = q.y[i] > y_bad_;
      q.u[i] = bad ? nan : u_;
      q.v[i] = bad ? nan : 0.0;
      q.w[i] = bad ? nan : 0.0;
      if (q.flag) q.flag[i] = ik::kFlowOk;  // the field does not even say so
    }
  }

 private:
  double u_, y_bad_;
};
}  // namespace

TEST(FailedLane, NonFiniteLaneFailsAndTheBatchGoesOn) {
  const double U = 30.0, y_bad = 0.35, X = 2.0, dt = 1e-3;
  PoisonedFlow poison(U, y_bad);
  ik::UniformFlow clean({U, 0, 0});
  auto cfgFor = [&](ik::Model m) {
    ik::IntegratorConfig cfg;
    cfg.model = m;
    cfg.aero = ik::AeroModel::SphereDrag;
    cfg.air_density = 1.2;
    cfg.gravity = {0, 0, 0};
    cfg.dt = dt;
    cfg.t_max = 5.0;
    cfg.stop_plane = ik::StopPlane{{X, 0, 0}, {1, 0, 0}};
    return cfg;
  };
  const int n = 21;
  auto stateOf = [](int i) {
    ik::FragmentState s;
    s.velocity = {0, -3.0 + 0.3 * i, 0};  // -3 .. +3 m/s upward
    return s;
  };
  auto goesBad = [](int i) { return -3.0 + 0.3 * i > 0.45; };  // vy 0.3 m/s rises ~0.24 m by x = 2 m
  for (ik::Model model : {ik::Model::Dof3, ik::Model::Dof4, ik::Model::Dof6}) {
    const auto cfg = cfgFor(model);
    ik::Integrator integ(cfg, poison), ref(cfg, clean);
    ik::ParticleBatch b(model, n), bref(model, n);
    for (int i = 0; i < n; ++i) {
      b.set(i, stateOf(i), lumpParams());
      bref.set(i, stateOf(i), lumpParams());
    }
    integ.run(b);
    ref.run(bref);
    // The good lanes alone, in a batch of their own, with the same flowfield.
    std::vector<int> good;
    for (int i = 0; i < n; ++i)
      if (!goesBad(i)) good.push_back(i);
    ik::ParticleBatch bg(model, good.size());
    for (std::size_t k = 0; k < good.size(); ++k) bg.set(k, stateOf(good[k]), lumpParams());
    integ.run(bg);
    int failed = 0;
    for (int i = 0; i < n; ++i) {
      const auto& ev = b.event(i);
      if (goesBad(i)) {
        ++failed;
        EXPECT_EQ(b.status(i), ik::Status::Failed) << name(model) << " lane " << i;
        for (int k = 0; k < 3; ++k) EXPECT_TRUE(std::isfinite(ev.state.position[k]));
        // where it happened: within a step of the poisoned region's edge, before the plane
        EXPECT_NEAR(ev.state.position[1], y_bad, 4.0 * dt) << name(model) << " lane " << i;
        EXPECT_LT(ev.state.position[0], X);
        EXPECT_LT(ev.t, bref.event(i).t);
      } else {
        ASSERT_EQ(b.status(i), ik::Status::Crossed) << name(model) << " lane " << i;
        EXPECT_EQ(bref.status(i), ik::Status::Crossed);
        EXPECT_NEAR(ev.state.position[0], X, 1e-12);
        // The same as in a clean flowfield, and bitwise the same as without the failing lanes.
        EXPECT_NEAR(ev.t, bref.event(i).t, 1e-12);
        EXPECT_NEAR(ev.state.position[1], bref.event(i).state.position[1], 1e-12);
        const std::size_t k = std::find(good.begin(), good.end(), i) - good.begin();
        EXPECT_EQ(ev.t, bg.event(k).t);
        EXPECT_EQ(ev.state.position[1], bg.event(k).state.position[1]);
        EXPECT_EQ(ev.state.velocity[0], bg.event(k).state.velocity[0]);
      }
    }
    EXPECT_EQ(failed, 9);
    EXPECT_EQ(b.activeCount(), 0u);
  }
}

// ---- sampling designs through the driver ----------------------------------------------------

namespace {
/// kSquareMc with another sampling method, sample count and output folder.
std::string squareMcWith(const std::string& sampling, int samples, const std::string& extra_mc = "") {
  std::string t = kSquareMc;
  auto put = [&](const std::string& from, const std::string& to) {
    const auto k = t.find(from);
    EXPECT_NE(k, std::string::npos) << from;
    t.replace(k, from.size(), to);
  };
  put("  samples: 400\n", "  samples: " + std::to_string(samples) + "\n  sampling: " + sampling + "\n" + extra_mc);
  return t;
}

bool sameRuns(const CampaignResult& a, const CampaignResult& b, const std::string& what) {
  if (a.samples.size() != b.samples.size()) {
    ADD_FAILURE() << what << ": " << a.samples.size() << " vs " << b.samples.size() << " samples";
    return false;
  }
  int bad = 0;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    const auto same = sameSample(a.samples[i], b.samples[i]);
    if (!same && ++bad <= 3) ADD_FAILURE() << same.message() << " (" << what << ")";
  }
  return bad == 0;
}
}  // namespace

TEST(CampaignSampling, LhsAndSobolSameWhateverThreadsAndBatchSize) {
  for (const char* m : {"lhs", "sobol"}) {
    const Case c = parseCase(squareMcWith(m, 300), "test.yaml");
    const CampaignResult ref = runCampaign(c, memoryOnly(1, 64));
    ASSERT_EQ(ref.samples.size(), 300u);
    EXPECT_TRUE(sameRuns(ref, runCampaign(c, memoryOnly(2, 64)), std::string(m) + " 2 threads"));
    EXPECT_TRUE(sameRuns(ref, runCampaign(c, memoryOnly(2, 1024)), std::string(m) + " batch 1024"));
    EXPECT_TRUE(sameRuns(ref, runCampaign(c, memoryOnly(1, 7)), std::string(m) + " batch 7"));
    // Not the random design's samples.
    const CampaignResult rnd = runCampaign(parseCase(squareMcWith("random", 300), "test.yaml"), memoryOnly(2, 64));
    EXPECT_NE(rnd.samples[0].varied, ref.samples[0].varied) << m;
  }
}

TEST(CampaignSampling, LhsVariesEveryKeyOnePerStratum) {
  // Uniform ranges of kSquareMc: each varied key takes one value in each of the N strata.
  const int n = 500;
  const Case c = parseCase(squareMcWith("lhs", n), "test.yaml");
  const CampaignResult r = runCampaign(c, memoryOnly(2, 128));
  ASSERT_EQ(r.samples.size(), static_cast<std::size_t>(n));
  const auto& vary = c.monte_carlo->vary;
  for (std::size_t j = 0; j < vary.size(); ++j) {
    const double lo = vary[j].dist.params[0], hi = vary[j].dist.params[1];
    std::vector<int> count(n, 0);
    for (const auto& s : r.samples) {
      const double u = (s.varied[j] - lo) / (hi - lo);
      const int k = std::clamp(static_cast<int>(std::floor(u * n)), 0, n - 1);
      ++count[k];
    }
    // Rounding of lo + (hi - lo) u may move a value across a stratum edge by an ulp at most.
    int empty = 0;
    for (int k = 0; k < n; ++k) empty += count[k] == 0;
    EXPECT_LE(empty, 2) << vary[j].key;
  }
}

// ---- failed samples and their reasons -------------------------------------------------------

TEST(CampaignFailures, InvalidSampledInputsFailWithACountedReason) {
  // A normal draw of the plate length goes negative now and then: those samples fail (before
  // they start) with a reason, the others run, and summary.json counts the reasons.
  std::string t = kSquareMc;
  const std::string from = "    fragment.length:      {uniform: [0.2 ft, 0.5 ft]}\n";
  t.replace(t.find(from), from.size(), "    fragment.length:      {normal: [0.2 ft, 0.15 ft]}\n");
  const Case c = parseCase(t, "test.yaml");
  const fs::path d = freshDir("failed_reasons");
  CampaignOptions o = memoryOnly(2, 64);
  o.write_outputs = true;
  o.out_dir = d.string();
  const CampaignResult r = runCampaign(c, o);
  ASSERT_EQ(r.samples.size(), 400u);
  int bad = 0;
  for (const auto& s : r.samples) {
    const bool negative = s.varied[0] <= 0;
    bad += negative;
    if (negative) {
      EXPECT_EQ(s.status, ik::Status::Failed) << "sample " << s.sample;
      EXPECT_EQ(s.reason, "invalid sampled inputs: fragment.length must be > 0") << "sample " << s.sample;
    } else {
      EXPECT_NE(s.status, ik::Status::Failed) << "sample " << s.sample;
    }
  }
  std::printf("normal plate length: %d of 400 samples drawn <= 0, failed\n", bad);
  ASSERT_GT(bad, 20);  // P(L <= 0) = Phi(-1.33) = 0.09: 37 expected
  const Json summary = Json::parse(slurp(d / "summary.json"));
  EXPECT_EQ(summary["failed_reasons"], Json({{"invalid sampled inputs: fragment.length must be > 0", bad}}))
      << summary["failed_reasons"];
  EXPECT_EQ(summary["counts"]["failed"], bad);
  // samples.csv keeps them, with the reason column, and reads back.
  const auto rows = readSamplesCsv(d / "samples.csv", r.varied_keys, {"engine_inlet"});
  ASSERT_EQ(rows.size(), 400u);
  for (const auto& s : rows) {
    if (s.status == ik::Status::Failed) {
      EXPECT_EQ(s.reason, "invalid sampled inputs: fragment.length must be > 0");
    }
  }
}

// ---- adaptive stopping ----------------------------------------------------------------------

namespace {
// Vacuum: y at the plane is y0 - g t^2 / 2 with y0 ~ U(0, 2 m); the strip is hit with p = 0.3.
std::string stripMc(int samples, const std::string& sampling, const std::string& stop_when, int trajectories = 3) {
  return R"yaml(units: si
model: 3dof
flowfield: {type: uniform, velocity: [0, 0, 0]}
gravity: [0, -9.80665, 0]
fragment: {shape: square_plate, length: 0.1, thickness: 0.01}
aero: {model: none}
release: {position: [0, 0, 0], velocity: [20, 0, 0]}
integration: {dt: 5e-3, t_max: 2}
stop: {plane: {axis: x, at: 10}}
targets:
  - name: strip
    circle: {center: [10, 0.3, 0], diameter: 0.6}
  - name: high
    circle: {center: [10, 1.2, 0], diameter: 0.4}
monte_carlo:
  samples: )yaml" +
         std::to_string(samples) + "\n  seed: 5\n  sampling: " + sampling + "\n" + stop_when + R"yaml(  vary:
    release.position[1]: {uniform: [0, 2]}
    release.velocity[0]: {uniform: [19, 21]}
output: {trajectories: )yaml" +
         std::to_string(trajectories) + R"yaml(, footprint_bins: 0.1, plots: false}
)yaml";
}

/// The first chunk boundary of `full` at which the Wilson half-width of target k is below h.
std::int64_t firstStop(const CampaignResult& full, std::size_t k, double h, std::int64_t chunk, std::int64_t min_n = 0) {
  std::int64_t hits = 0;
  const auto n = static_cast<std::int64_t>(full.samples.size());
  for (std::int64_t i = 0; i < n; ++i) {
    hits += full.samples[static_cast<std::size_t>(i)].hits[k];
    const std::int64_t b = i + 1;
    if ((b % chunk == 0 || b == n) && b >= min_n && wilsonHalfWidth(hits, b) < h) return b;
  }
  return n;
}
}  // namespace

TEST(CampaignStopWhen, StopsAtTheFirstChunkBoundaryWhereTheIntervalIsNarrow) {
  const int n = 20000;
  const std::int64_t chunk = chunkSize(n);
  ASSERT_EQ(chunk, 1251);
  const CampaignResult full = runCampaign(parseCase(stripMc(n, "random", ""), "t.yaml"), memoryOnly(2, 256));
  ASSERT_EQ(full.samples.size(), static_cast<std::size_t>(n));
  EXPECT_FALSE(full.stopped_early);
  // p = 0.3: a half-width of 0.01 needs about 1.96^2 0.21 / 0.01^2 = 8067 samples.
  const std::int64_t expect = firstStop(full, 0, 0.01, chunk);
  std::printf("stop_when strip 0.01: the full run's prefix first qualifies at %lld samples\n", (long long)expect);
  ASSERT_GT(expect, 5 * chunk);
  ASSERT_LT(expect, n);
  const Case c = parseCase(stripMc(n, "random", "  stop_when: {target: strip, ci_halfwidth: 0.01}\n"), "t.yaml");
  for (const auto& [threads, batch] : {std::pair{1, 64}, std::pair{2, 256}, std::pair{2, 4096}}) {
    const CampaignResult r = runCampaign(c, memoryOnly(threads, static_cast<std::size_t>(batch)));
    EXPECT_TRUE(r.stopped_early);
    ASSERT_EQ(static_cast<std::int64_t>(r.samples.size()), expect) << threads << " threads, batch " << batch;
    for (std::size_t i = 0; i < r.samples.size(); ++i)
      ASSERT_TRUE(sameSample(r.samples[i], full.samples[i])) << "sample " << i;
    EXPECT_LT(r.stop_ci_halfwidth, 0.01);
    EXPECT_EQ(r.samples_requested, n);
  }
  // min_samples holds it back; another target with its own probability stops elsewhere.
  const Case late = parseCase(
      stripMc(n, "random", "  stop_when: {target: strip, ci_halfwidth: 0.01, min_samples: 12000}\n"), "t.yaml");
  const CampaignResult rl = runCampaign(late, memoryOnly(2, 256));
  EXPECT_EQ(static_cast<std::int64_t>(rl.samples.size()), firstStop(full, 0, 0.01, chunk, 12000));
  EXPECT_GE(rl.samples.size(), 12000u);
  const Case high = parseCase(stripMc(n, "random", "  stop_when: {target: high, ci_halfwidth: 0.01}\n"), "t.yaml");
  EXPECT_EQ(static_cast<std::int64_t>(runCampaign(high, memoryOnly(2, 256)).samples.size()), firstStop(full, 1, 0.01, chunk));
  // Never met: all samples, not stopped early.
  const Case never = parseCase(stripMc(n, "random", "  stop_when: {target: strip, ci_halfwidth: 0.001}\n"), "t.yaml");
  const CampaignResult rn = runCampaign(never, memoryOnly(2, 256));
  EXPECT_EQ(rn.samples.size(), static_cast<std::size_t>(n));
  EXPECT_FALSE(rn.stopped_early);
}

TEST(CampaignStopWhen, SummarySaysItStoppedEarlyAndWhere) {
  const int n = 20000;
  const Case c = parseCase(stripMc(n, "sobol", "  stop_when: {target: strip, ci_halfwidth: 0.01}\n"), "t.yaml");
  const fs::path d = freshDir("stop_summary");
  CampaignOptions o = memoryOnly(2, 256);
  o.write_outputs = true;
  o.out_dir = d.string();
  const CampaignResult r = runCampaign(c, o);
  ASSERT_TRUE(r.stopped_early);
  const std::string rows = std::to_string(r.samples.size());
  const Json summary = Json::parse(slurp(d / "summary.json"));
  EXPECT_EQ(summary["stopped_early"], true);
  EXPECT_EQ(summary["samples"], r.samples.size());
  EXPECT_EQ(summary["samples_requested"], 20000);
  EXPECT_EQ(summary["stop_when"]["samples_at_stop"], r.samples.size()) << summary;
  EXPECT_EQ(summary["stop_when"]["target"], "strip");
  EXPECT_EQ(summary["stop_when"]["ci_halfwidth"], 0.01);
  EXPECT_EQ(summary["stop_when"]["checked_every"], chunkSize(n));
  EXPECT_LT(summary["stop_when"]["achieved_ci_halfwidth"].get<double>(), 0.01);
  const std::string csv = slurp(d / "samples.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(r.samples.size()) + 1);
  const std::string ck = slurp(d / "checkpoint.json");
  EXPECT_NE(ck.find("\"samples_done\": " + rows + ","), std::string::npos) << ck;
  EXPECT_NE(ck.find("\"complete\": true"), std::string::npos);
  EXPECT_NE(ck.find("\"stopped_early\": true"), std::string::npos);
  // Without stop_when: "stopped_early": false, "stop_when": null.
  const fs::path d2 = freshDir("stop_summary_none");
  o.out_dir = d2.string();
  runCampaign(parseCase(stripMc(300, "sobol", ""), "t.yaml"), o);
  const std::string s2 = slurp(d2 / "summary.json");
  EXPECT_NE(s2.find("\"stopped_early\": false,\n  \"stop_when\": null\n}"), std::string::npos) << s2;
}

TEST(CampaignStopWhen, CaseFileChecksTheKeys) {
  auto error = [](const std::string& stop) {
    try {
      parseCase(stripMc(100, "random", stop), "t.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(error("  stop_when: {target: inlet, ci_halfwidth: 0.01}\n").find("no target is named \"inlet\" (targets: strip, high)"),
            std::string::npos);
  EXPECT_NE(error("  stop_when: {target: strip, ci_halfwidth: 0}\n").find("monte_carlo.stop_when.ci_halfwidth"),
            std::string::npos);
  EXPECT_NE(error("  stop_when: {target: strip, ci_halfwidth: 0.7}\n").find("(0, 0.5]"), std::string::npos);
  EXPECT_NE(error("  stop_when: {target: strip}\n").find("monte_carlo.stop_when.ci_halfwidth: required key is missing"),
            std::string::npos);
  EXPECT_NE(error("  stop_when: {target: strip, ci_halfwidth: 0.01, ci: 2}\n").find("unknown key"), std::string::npos);
  EXPECT_NE(error("  stop_when: {target: strip, ci_halfwidth: 0.01, min_samples: -1}\n").find("min_samples"),
            std::string::npos);
  const Case c = parseCase(stripMc(100, "random", "  stop_when: {target: high, ci_halfwidth: 0.02, min_samples: 50}\n"), "t.yaml");
  ASSERT_TRUE(c.monte_carlo->stop_when);
  EXPECT_EQ(c.monte_carlo->stop_when->target, "high");
  EXPECT_EQ(c.monte_carlo->stop_when->ci_halfwidth, 0.02);
  EXPECT_EQ(c.monte_carlo->stop_when->min_samples, 50);
  EXPECT_NE(caseToJson(c).find("\"stop_when\": {"), std::string::npos);
}

// ---- --resume -------------------------------------------------------------------------------

namespace {

/// The text of every output file of a campaign folder (relative path -> content), with
/// summary.json's wall time, rate and output.dir lines taken out.
std::map<std::string, std::string> outputsOf(const fs::path& d) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(d)) {
    if (!e.is_regular_file()) continue;
    std::string text = slurp(e.path());
    const std::string rel = fs::relative(e.path(), d).string();
    if (rel == "summary.json") {
      std::string kept;
      std::size_t pos = 0;
      while (pos < text.size()) {
        const std::size_t nl = std::min(text.find('\n', pos), text.size());
        const std::string line = text.substr(pos, nl - pos);
        // The run's wall time and rate differ, and so does output.dir in the case echo (the two
        // runs compared write to two folders).
        if (line.find("\"wall_time_s\"") == std::string::npos && line.find("\"samples_per_second\"") == std::string::npos &&
            line.find("\"dir\": ") == std::string::npos)
          kept += line + "\n";
        pos = nl + 1;
      }
      text = kept;
    }
    out[rel] = text;
  }
  return out;
}

void expectSameOutputs(const fs::path& a, const fs::path& b) {
  const auto oa = outputsOf(a), ob = outputsOf(b);
  std::vector<std::string> na, nb;
  for (const auto& [k, v] : oa) na.push_back(k);
  for (const auto& [k, v] : ob) nb.push_back(k);
  EXPECT_EQ(na, nb) << "the folders hold different files";
  for (const auto& [k, v] : oa) {
    const auto it = ob.find(k);
    if (it == ob.end()) continue;
    EXPECT_TRUE(v == it->second) << k << " differs between " << a << " and " << b;
  }
}

/// Cuts samples.csv after `rows` rows plus part of the next, as an interruption would leave it,
/// and removes what the end of a run writes.
void interrupt(const fs::path& d, std::int64_t rows, std::int64_t checkpoint_rows) {
  const std::string csv = slurp(d / "samples.csv");
  std::size_t pos = csv.find('\n');
  for (std::int64_t k = 0; k < rows; ++k) pos = csv.find('\n', pos + 1);
  ASSERT_NE(pos, std::string::npos);
  {
    std::ofstream o(d / "samples.csv", std::ios::binary | std::ios::trunc);
    o << csv.substr(0, pos + 1 + 17);  // and 17 characters of the next row
  }
  fs::remove(d / "summary.json");
  fs::remove(d / "footprint.csv");
  fs::remove_all(d / "trajectories");
  // What a kill in the middle of an atomic write leaves behind (resume clears it).
  std::ofstream(d / "checkpoint.json.tmp.4242") << "{\"program\": \"icet";
  Json ck = Json::parse(slurp(d / "checkpoint.json"));
  ck["samples_done"] = checkpoint_rows;
  ck["complete"] = false;
  // What the last sync before the checkpoint put on the disk: its first checkpoint_rows rows.
  std::size_t synced = csv.find('\n');
  for (std::int64_t r = 0; r < checkpoint_rows; ++r) synced = csv.find('\n', synced + 1);
  const std::string head = csv.substr(0, synced + 1);
  ASSERT_TRUE(ck.contains("samples_csv_synced"));
  ck["samples_csv_synced"] = {{"rows", checkpoint_rows}, {"bytes", head.size()}, {"fnv1a", hex16(fnv1a(head))}};
  std::ofstream(d / "checkpoint.json", std::ios::binary | std::ios::trunc) << jsonText(ck);
}

/// checkpoint.json as an icetraj before samples_csv_synced wrote it.
void dropSyncedRecord(const fs::path& d) {
  Json ck = Json::parse(slurp(d / "checkpoint.json"));
  ASSERT_EQ(ck.erase("samples_csv_synced"), 1u);
  std::ofstream(d / "checkpoint.json", std::ios::binary | std::ios::trunc) << jsonText(ck);
}

CampaignOptions writing(const fs::path& d, int threads, std::size_t batch) {
  CampaignOptions o = memoryOnly(threads, batch);
  o.write_outputs = true;
  o.out_dir = d.string();
  return o;
}

std::string inputErrorOf(const Case& c, const CampaignOptions& o) {
  try {
    runCampaign(c, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(CampaignResume, CompletesAnInterruptedRunWithTheSameOutputs) {
  for (const char* sampling : {"random", "lhs", "sobol"}) {
    SCOPED_TRACE(sampling);
    const Case c = parseCase(stripMc(3000, sampling, "", 5), "t.yaml");
    const std::int64_t chunk = chunkSize(3000);
    const fs::path ref = freshDir(std::string("resume_ref_") + sampling), cut = freshDir(std::string("resume_cut_") + sampling);
    runCampaign(c, writing(ref, 2, 128));
    ASSERT_TRUE(fs::exists(ref / "checkpoint.json"));
    // Interrupted mid-chunk (after the first 3 trajectories' samples, before the 5th's), and at
    // a chunk edge; resumed with other threads and batch sizes.
    for (const std::int64_t rows : {std::int64_t{3}, 2 * chunk + 17, 3 * chunk}) {
      runCampaign(c, writing(cut, 1, 64));
      interrupt(cut, rows, std::max<std::int64_t>(0, rows - 5));
      CampaignOptions o = writing(cut, 2, rows % 2 ? 1000 : 33);  // summary.json reports the thread count
      o.resume = true;
      const CampaignResult r = runCampaign(c, o);
      EXPECT_EQ(r.resumed_from, rows);
      EXPECT_EQ(r.samples.size(), 3000u);
      expectSameOutputs(ref, cut);
    }
    // Resuming a finished campaign changes nothing.
    CampaignOptions o = writing(cut, 2, 64);
    o.resume = true;
    EXPECT_EQ(runCampaign(c, o).resumed_from, 3000);
    expectSameOutputs(ref, cut);
  }
}

// monte_carlo.method: subset_simulation writes samples.csv batch by batch (level 0, then each
// chain step), with its level, chain, step and limit_state; --resume replays the algorithm and
// takes the kept rows' trajectories instead of integrating them. The vacuum flight of
// analysis_campaign_test.cpp with its criterion (its margin is in the limit state, its column in
// samples.csv before the subset's own).
std::string subsetVacuumCase(int seed) { return vacuumSubsetCase(seed, 200, true); }

TEST(CampaignResume, SubsetSimulationReplaysTheKeptRows) {
  const Case c = parseCase(subsetVacuumCase(3), "t.yaml");
  const fs::path ref = freshDir("resume_subset_ref"), cut = freshDir("resume_subset_cut");
  const CampaignResult whole = runCampaign(c, writing(ref, 2, 128));
  ASSERT_TRUE(whole.subset);
  const std::int64_t total = whole.subset->trajectories;
  ASSERT_GT(whole.subset->levels, 2);
  const std::string csv = slurp(ref / "samples.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')).substr(csv.find(",strip,strip.fast,reason,level,chain,step,limit_state")),
            ",strip,strip.fast,reason,level,chain,step,limit_state");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), total + 1);
  // Cut inside level 0, at its end, inside a chain step of level 1 and inside the last level;
  // resumed with other batch sizes.
  for (const std::int64_t rows : {std::int64_t{3}, std::int64_t{200}, std::int64_t{200 + 27}, total - 7}) {
    SCOPED_TRACE(rows);
    runCampaign(c, writing(cut, 1, 64));
    interrupt(cut, rows, std::max<std::int64_t>(0, rows - 5));
    CampaignOptions o = writing(cut, 2, rows % 2 ? 1000 : 33);
    o.resume = true;
    const CampaignResult r = runCampaign(c, o);
    EXPECT_EQ(r.resumed_from, rows);
    ASSERT_TRUE(r.subset);
    EXPECT_EQ(r.subset->trajectories, total);
    EXPECT_EQ(r.subset->probability, whole.subset->probability);
    EXPECT_EQ(r.samples.size(), 200u);  // level 0's rows
    EXPECT_LT(r.particle_steps, whole.particle_steps);  // the kept rows were not integrated again
    expectSameOutputs(ref, cut);
  }
  // Resuming a finished campaign changes nothing; another seed's checkpoint is refused.
  CampaignOptions o = writing(cut, 2, 64);
  o.resume = true;
  EXPECT_EQ(runCampaign(c, o).resumed_from, total);
  expectSameOutputs(ref, cut);
  const std::string e = inputErrorOf(parseCase(subsetVacuumCase(4), "t.yaml"), o);
  EXPECT_NE(e.find("it was started with seed 3, this run has seed 4"), std::string::npos) << e;
  expectSameOutputs(ref, cut);
}

// A kept row that the replay does not make where samples.csv says (an edited file whose
// checkpoint has no synced record) is refused, naming the row.
TEST(CampaignResume, SubsetSimulationRefusesARowMadeElsewhere) {
  const Case c = parseCase(subsetVacuumCase(3), "t.yaml");
  const fs::path d = freshDir("resume_subset_edited");
  runCampaign(c, writing(d, 2, 128));
  interrupt(d, 250, 240);
  dropSyncedRecord(d);
  std::string csv = slurp(d / "samples.csv");
  const std::string row = "\n210,";
  const std::size_t at = csv.find(row);
  ASSERT_NE(at, std::string::npos);
  const std::size_t end = csv.find('\n', at + 1);
  std::string line = csv.substr(at + 1, end - at - 1);
  // Its step field (the one before limit_state, the last) from 1 to 7.
  const std::size_t before_g = line.rfind(','), before_step = line.rfind(',', before_g - 1);
  ASSERT_EQ(line.substr(before_step + 1, before_g - before_step - 1), "1");
  line.replace(before_step + 1, before_g - before_step - 1, "7");
  csv.replace(at + 1, end - at - 1, line);
  std::ofstream(d / "samples.csv", std::ios::binary | std::ios::trunc) << csv;
  CampaignOptions o = writing(d, 2, 64);
  o.resume = true;
  try {
    runCampaign(c, o);
    FAIL() << "an edited samples.csv was resumed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("samples.csv row 210 says level 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("step 7"), std::string::npos) << e.what();
  }
}

TEST(CampaignResume, WithAdaptiveStoppingStopsWhereTheUninterruptedRunStops) {
  const Case c = parseCase(stripMc(20000, "lhs", "  stop_when: {target: strip, ci_halfwidth: 0.01}\n", 4), "t.yaml");
  const fs::path ref = freshDir("resume_stop_ref"), cut = freshDir("resume_stop_cut");
  const CampaignResult full = runCampaign(c, writing(ref, 2, 256));
  ASSERT_TRUE(full.stopped_early);
  const auto stop = static_cast<std::int64_t>(full.samples.size());
  const std::int64_t chunk = chunkSize(20000);
  for (const std::int64_t rows : {chunk + 5, stop - chunk, stop}) {
    runCampaign(c, writing(cut, 1, 64));
    interrupt(cut, rows, rows);
    CampaignOptions o = writing(cut, 2, 512);
    o.resume = true;
    const CampaignResult r = runCampaign(c, o);
    EXPECT_TRUE(r.stopped_early);
    EXPECT_EQ(static_cast<std::int64_t>(r.samples.size()), stop);
    expectSameOutputs(ref, cut);
  }
}

TEST(CampaignResume, RefusesAnotherCaseSeedOrSampleCount) {
  const Case c = parseCase(stripMc(1000, "random", "", 2), "t.yaml");
  const fs::path d = freshDir("resume_refuse");
  runCampaign(c, writing(d, 2, 64));
  interrupt(d, 400, 400);
  CampaignOptions o = writing(d, 2, 64);
  o.resume = true;
  o.seed = 6;
  std::string e = inputErrorOf(c, o);
  EXPECT_NE(e.find("it was started with seed 5, this run has seed 6 (pass --seed 5)"), std::string::npos) << e;
  o.seed.reset();
  o.samples = 2000;
  e = inputErrorOf(c, o);
  EXPECT_NE(e.find("it was started for 1000 samples, this run asks for 2000"), std::string::npos) << e;
  o.samples.reset();
  std::string other = stripMc(1000, "random", "", 2);
  other.replace(other.find("thickness: 0.01"), 15, "thickness: 0.02");
  e = inputErrorOf(parseCase(other, "t.yaml"), o);
  EXPECT_NE(e.find("the case differs from the one that started it"), std::string::npos) << e;
  e = inputErrorOf(parseCase(stripMc(1000, "sobol", "", 2), "t.yaml"), o);
  EXPECT_NE(e.find("it was started with sampling random, this case says sobol"), std::string::npos) << e;
  // The refusals left the folder alone: the same case still resumes.
  EXPECT_EQ(runCampaign(c, o).resumed_from, 400);
  // samples.csv without a checkpoint: nothing says what wrote it.
  fs::remove(d / "checkpoint.json");
  e = inputErrorOf(c, o);
  EXPECT_NE(e.find("has samples.csv but no checkpoint.json"), std::string::npos) << e;
  // Nothing at all: a fresh start.
  fs::remove_all(d);
  EXPECT_EQ(runCampaign(c, o).resumed_from, 0);
  EXPECT_TRUE(fs::exists(d / "summary.json"));
  // An edited kept row: the checkpoint's digest of the synced rows no longer matches.
  interrupt(d, 500, 500);
  std::string csv = slurp(d / "samples.csv");
  const std::size_t row1 = csv.find(",crossed,", csv.find("\n1,"));
  csv.replace(row1, 9, ",timeout,");  // sample 1's status
  std::ofstream(d / "samples.csv", std::ios::binary | std::ios::trunc) << csv;
  e = inputErrorOf(c, o);
  EXPECT_NE(e.find("samples.csv no longer begins with the 500 rows this campaign wrote and synced"), std::string::npos)
      << e;
  // A checkpoint without that record (an older icetraj's) still resumes, and the edit is caught
  // on the trajectories' samples, which resume recomputes.
  dropSyncedRecord(d);
  try {
    runCampaign(c, o);
    ADD_FAILURE() << "an edited samples.csv was resumed";
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("sample 1 computes differently from its row in samples.csv"), std::string::npos)
        << err.what();
  }
}

// The rows a resume keeps must begin with the ones the checkpoint saw synced: more rows after
// them (written, not synced, when the run was killed) are kept; fewer, or other bytes, refused.
TEST(CampaignResume, KeptRowsMustBeginWithTheSyncedOnes) {
  const Case c = parseCase(stripMc(1000, "random", "", 2), "t.yaml");
  const fs::path ref = freshDir("resume_synced_ref"), d = freshDir("resume_synced");
  runCampaign(c, writing(ref, 2, 64));
  runCampaign(c, writing(d, 2, 64));
  CampaignOptions o = writing(d, 2, 64);
  o.resume = true;
  interrupt(d, 600, 300);  // 600 rows on the disk, 300 of them synced
  EXPECT_EQ(runCampaign(c, o).resumed_from, 600);
  expectSameOutputs(ref, d);
  interrupt(d, 600, 300);
  const std::string csv = slurp(d / "samples.csv");
  std::ofstream(d / "samples.csv", std::ios::binary | std::ios::trunc) << csv.substr(0, csv.size() / 3);
  const std::string e = inputErrorOf(c, o);
  EXPECT_NE(e.find("samples.csv no longer begins with the 300 rows this campaign wrote and synced (it holds "),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("run without --resume to start over"), std::string::npos) << e;
  // A damaged record is a damaged checkpoint.
  std::string ck = slurp(d / "checkpoint.json");
  ck.replace(ck.find("\"fnv1a\": \"") + 10, 3, "xyz");
  std::ofstream(d / "checkpoint.json", std::ios::binary | std::ios::trunc) << ck;
  const std::string e2 = inputErrorOf(c, o);
  EXPECT_NE(e2.find("is not a readable checkpoint (samples_csv_synced"), std::string::npos) << e2;
}

// A checkpoint of icetraj 0.1.0 (tests/data/checkpoints/README.md): its case_hash hashed the
// hand-written case echo, so it would read as "the case differs"; it is refused with the reason.
TEST(CampaignResume, ACheckpointOfAnOlderFormatIsRefusedWithTheReason) {
  const fs::path fixture = fs::path(ICETRAJ_SOURCE_DIR) / "tests/data/checkpoints/format1_plate_2d_mc";
  const fs::path d = freshDir("resume_format1");
  for (const char* f : {"checkpoint.json", "samples.csv"}) fs::copy_file(fixture / f, d / f);
  const Case c = loadCase((fixture / "case.yaml").string());
  CampaignOptions o = writing(d, 2, 64);
  o.samples = 1000;
  o.resume = true;
  const std::string e = inputErrorOf(c, o);
  EXPECT_NE(e.find("cannot resume " + d.string() + ": its checkpoint.json was written by an older icetraj (version "
                   "0.1.0, checkpoint format 1), which computes the campaign's identity (case_hash) differently"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("run without --resume to start over"), std::string::npos) << e;
  EXPECT_EQ(e.find("the case differs"), std::string::npos) << e;
  // A run without --resume does not throw the interrupted samples away either: it says why it
  // cannot complete them, and what to do.
  o.resume = false;
  const std::string e2 = inputErrorOf(c, o);
  EXPECT_NE(e2.find("holds an interrupted campaign (256 of 1000 samples done) written by an older icetraj (version "
                    "0.1.0, checkpoint format 1), which this icetraj cannot resume"),
            std::string::npos)
      << e2;
  EXPECT_NE(e2.find("pass --overwrite to start over"), std::string::npos) << e2;
  EXPECT_EQ(fs::file_size(d / "samples.csv"), fs::file_size(fixture / "samples.csv"));  // left alone
  // --overwrite starts over, with a checkpoint of this format.
  o.overwrite = true;
  EXPECT_EQ(runCampaign(c, o).samples.size(), 1000u);
  const Json ck = Json::parse(slurp(d / "checkpoint.json"));
  EXPECT_EQ(ck["format"], 2);
  EXPECT_EQ(ck["complete"], true);
}

TEST(CampaignResume, TheCaseHashCoversTheFilesTheCaseNames) {
  // A resume after the aero table (or the mesh, a surface) changed mixed two campaigns' samples:
  // only the file's path was hashed.
  Case c = parseCase(stripMc(100, "random", "", 0), "t.yaml");
  const fs::path d = freshDir("resume_hash_files");
  const fs::path table = d / "table.csv";
  std::ofstream(table) << "alpha_deg,CL,CD,Cm,CSF\n0,0,1.2,0,0\n";
  c.aero.table = table.string();
  const std::string h0 = campaignHash(c);
  EXPECT_EQ(campaignHash(c), h0);
  std::ofstream(table) << "alpha_deg,CL,CD,Cm,CSF\n0,0,3.6,0,0\n";
  EXPECT_NE(campaignHash(c), h0);
  std::ofstream(table) << "alpha_deg,CL,CD,Cm,CSF\n0,0,1.2,0,0\n";
  EXPECT_EQ(campaignHash(c), h0);
}

TEST(CampaignResume, AFreshRunKeepsAnInterruptedCampaignUnlessToldToOverwrite) {
  const Case c = parseCase(stripMc(1000, "random", "", 3), "t.yaml");
  const fs::path d = freshDir("resume_forgotten");
  runCampaign(c, writing(d, 2, 64));
  interrupt(d, 400, 400);
  // A forgotten --resume: refused, and the folder is left as it was.
  std::string e = inputErrorOf(c, writing(d, 2, 64));
  EXPECT_NE(e.find("holds an interrupted campaign (400 of 1000 samples done): pass --resume to complete it, or "
                   "--overwrite to start over"),
            std::string::npos)
      << e;
  const std::string kept = slurp(d / "samples.csv");
  EXPECT_EQ(std::count(kept.begin(), kept.end(), '\n'), 401);  // the header and the 400 rows
  // --overwrite starts over; the previous run's own outputs go (its 3 trajectories, with a
  // 1-trajectory run now), other files stay.
  std::ofstream(d / "notes.txt") << "mine\n";
  CampaignOptions o = writing(d, 2, 64);
  o.overwrite = true;
  const Case one = parseCase(stripMc(1000, "random", "", 1), "t.yaml");
  runCampaign(one, o);
  EXPECT_TRUE(fs::exists(d / "trajectories" / "sample_0.csv"));
  EXPECT_FALSE(fs::exists(d / "trajectories" / "sample_2.csv"));
  EXPECT_TRUE(fs::exists(d / "notes.txt"));
  // A complete campaign is simply run again.
  EXPECT_EQ(runCampaign(c, writing(d, 2, 64)).samples.size(), 1000u);
}

TEST(CampaignResume, TwoRunsCannotShareAnOutputFolder) {
  // Two runs into one folder interleaved their rows in samples.csv; the second is now refused.
  const Case c = parseCase(stripMc(200, "random", "", 0), "t.yaml");
  const fs::path d = freshDir("resume_lock");
  const int fd = ::open((d / ".icetraj.lock").c_str(), O_CREAT | O_RDWR, 0644);  // the other run's lock
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string e = inputErrorOf(c, writing(d, 2, 64));
  EXPECT_NE(e.find("is in use by another icetraj-batch run"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(d / "samples.csv"));
  ::close(fd);  // the other run ends: this one may go
  EXPECT_EQ(runCampaign(c, writing(d, 2, 64)).samples.size(), 200u);
}

// ---- a real run, killed and resumed ---------------------------------------------------------

namespace {

const std::string kBatchExe = std::string(ICETRAJ_BINARY_DIR) + "/tools/icetraj-batch";

/// Starts icetraj-batch with `args`, its stdout and stderr into `log`.
pid_t spawnBatch(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv_s{kBatchExe};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(kBatchExe.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

/// Waits for the process: its exit code, or -signal.
int waitFor(pid_t pid) {
  int st = 0;
  ::waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
}

int runBatch(const std::vector<std::string>& args, const fs::path& log) { return waitFor(spawnBatch(args, log)); }

std::int64_t csvRows(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return std::max<std::int64_t>(0, std::count(text.begin(), text.end(), '\n') - 1);
}

}  // namespace

TEST(CampaignResume, KilledRunResumedByTheProgramEqualsAnUninterruptedRun) {
  if (!fs::exists(kBatchExe)) GTEST_SKIP() << kBatchExe << " is not built";
  const fs::path base = freshDir("kill");
  const int n = 6000;
  const std::int64_t chunk = chunkSize(n);
  const fs::path yaml = base / "case.yaml";
  std::ofstream(yaml) << squareMcWith("lhs", n);
  const fs::path ref = base / "ref", cut = base / "cut";
  const std::vector<std::string> common{yaml.string(), "--no-plots", "--threads", "2"};
  auto args = [&](const fs::path& out, std::vector<std::string> more) {
    std::vector<std::string> a = common;
    a.push_back("--out");
    a.push_back(out.string());
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  ASSERT_EQ(runBatch(args(ref, {"--quiet"}), base / "ref.log"), 0) << slurp(base / "ref.log");

  // Kill it with SIGKILL once a few chunks are on disk (it cannot clean up: the worst case).
  const pid_t pid = spawnBatch(args(cut, {"--quiet"}), base / "cut.log");
  std::int64_t rows = 0;
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  bool exited = false;
  while ((rows = csvRows(cut / "samples.csv")) < 2 * chunk) {
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    ASSERT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(120)) << "no rows appeared";
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_FALSE(exited) << "the run finished before it could be killed (" << rows << " rows)";
  ::kill(pid, SIGKILL);
  EXPECT_EQ(waitFor(pid), -SIGKILL);
  rows = csvRows(cut / "samples.csv");
  std::printf("killed icetraj-batch with %lld of %d rows in samples.csv\n", (long long)rows, n);
  ASSERT_LT(rows, n);
  ASSERT_TRUE(fs::exists(cut / "checkpoint.json"));
  EXPECT_FALSE(fs::exists(cut / "summary.json"));

  // Another seed or another case is refused, with exit code 2, and leaves the folder alone.
  EXPECT_EQ(runBatch(args(cut, {"--quiet", "--resume", "--seed", "99"}), base / "seed.log"), 2);
  EXPECT_NE(slurp(base / "seed.log").find("cannot resume"), std::string::npos) << slurp(base / "seed.log");
  EXPECT_EQ(runBatch(args(cut, {"--quiet", "--resume", "--samples", "7000"}), base / "samples.log"), 2);
  EXPECT_GE(csvRows(cut / "samples.csv"), rows - 1);

  // --resume completes it; every output equals the uninterrupted run's.
  ASSERT_EQ(runBatch(args(cut, {"--resume"}), base / "resume.log"), 0) << slurp(base / "resume.log");
  EXPECT_NE(slurp(base / "resume.log").find("resumed: "), std::string::npos) << slurp(base / "resume.log");
  expectSameOutputs(ref, cut);
  fs::remove_all(base);
}

// ---- progress on stderr ---------------------------------------------------------------------

TEST(CampaignProgress, LinesOnAPipeAndSilenceWithQuiet) {
  if (!fs::exists(kBatchExe)) GTEST_SKIP() << kBatchExe << " is not built";
  const fs::path base = freshDir("progress");
  const fs::path yaml = base / "case.yaml";
  std::ofstream(yaml) << stripMc(2000, "random", "  stop_when: {target: strip, ci_halfwidth: 0.06}\n");
  // Not a terminal here: plain lines ("icetraj: done/total samples, rate, ETA"), the last with
  // the stop; stdout has the report.
  ASSERT_EQ(runBatch({yaml.string(), "--no-plots", "--out", (base / "a").string()}, base / "a.log"), 0);
  const std::string a = slurp(base / "a.log");
  EXPECT_NE(a.find("icetraj: 256/2000 samples, "), std::string::npos) << a;
  EXPECT_NE(a.find(" samples/s, ETA 0 s; stopped early: strip 95% half-width"), std::string::npos) << a;
  EXPECT_NE(a.find("stopped early at 256 of 2000 samples"), std::string::npos) << a;
  EXPECT_EQ(a.find('\r'), std::string::npos) << "a terminal bar on a pipe";
  ASSERT_EQ(runBatch({yaml.string(), "--no-plots", "--quiet", "--out", (base / "b").string()}, base / "b.log"), 0);
  EXPECT_EQ(slurp(base / "b.log").find("icetraj:"), std::string::npos) << slurp(base / "b.log");
  fs::remove_all(base);
}

}  // namespace icetraj::io

namespace icetraj::io {
namespace {

// Wall impacts in a mesh flowfield: fragments dropped in vacuum onto the wall y = 0 of a 2D mesh
// from x0 ~ U(0.05, 0.95) all strike it at x0; the tally puts each on the wall edge that holds
// x0, the per-boundary count in summary.json is the sample count, and impacts.vtu is written.
TEST(CampaignImpacts, DroppedFragmentsAreTalliedOnTheFaceUnderThem) {
  const fs::path dir = freshDir("impacts");
  mesh::RawMesh raw = mesh::planarMesh(10, 4, {0, 0, 0}, {1, 1, 0}, 0.0, 7);
  const double a[3] = {0, 0, 0};
  const double G[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  mesh::addLinearField(raw, "U", 3, a, G, false);
  writeVtu((dir / "box.vtu").string(), raw);
  const std::string text = "units: si\nmodel: 3dof\nflowfield: {type: mesh, file: " + (dir / "box.vtu").string() +
                           R"yaml(}
gravity: [0, -9.80665, 0]
fragment: {shape: square_plate, length: 0.01, thickness: 0.001}
aero: {model: none}
release: {position: [0.5, 0.5, 0]}
integration: {dt: 1e-3, t_max: 2}
monte_carlo:
  samples: 500
  seed: 5
  vary:
    release.position[0]: {uniform: [0.05, 0.95]}
output: {trajectories: 0, plots: false, dir: )yaml" + (dir / "out").string() + "}\n";
  const Case c = parseCase(text, (dir / "case.yaml").string());
  CampaignOptions o = memoryOnly(2, 64);
  o.write_outputs = true;
  const CampaignResult r = runCampaign(c, o);
  ASSERT_EQ(r.samples.size(), 500u);
  std::vector<int> expected(10, 0);
  for (const auto& s : r.samples) {
    ASSERT_EQ(s.status, ik::Status::Impact) << s.sample;
    EXPECT_NEAR(s.position[1], 0.0, 1e-9);
    ++expected[std::min(9, int(s.varied[0] * 10))];
  }
  // The same tally the campaign wrote, recomputed here to look at each face.
  mesh::MeshOptions mo;
  const auto flow = std::make_unique<mesh::MeshFlowField>(mesh::buildMesh(readVtu((dir / "box.vtu").string()), mo));
  const ImpactTally t = tallyImpacts(*flow, r.samples);
  ASSERT_EQ(t.boundaries.size(), 1u);
  EXPECT_EQ(t.boundaries[0].name, "wall");
  EXPECT_EQ(t.boundaries[0].impacts, 500);
  EXPECT_EQ(t.unassigned, 0);
  std::vector<int> got(10, 0);
  for (const auto& [face, count] : t.faces) {
    std::int32_t nodes[4];
    flow->mesh().faceNodes(face.first, face.second, nodes);
    const double xm = 0.5 * (flow->mesh().node(nodes[0])[0] + flow->mesh().node(nodes[1])[0]);
    got[std::min(9, int(xm * 10))] += int(count);
  }
  EXPECT_EQ(got, expected);
  const Json summary = Json::parse(slurp(dir / "out" / "summary.json"));
  EXPECT_EQ(summary["impacts"], Json({{"samples", 500},
                                      {"unassigned", 0},
                                      {"boundaries", Json::array({{{"name", "wall"}, {"impacts", 500}, {"probability", 1.0}}})}}))
      << summary["impacts"];
  EXPECT_TRUE(fs::is_regular_file(dir / "out" / "impacts.vtu"));
}

TEST(CampaignImpacts, DroppedOntoAnImpactSurfaceInUniformFlow) {
  // stop.impact_surfaces: the unit cube [0, 1]^3 of tests/data/shapes/cube.stl as a wall in still
  // air. Dropped from rest at height h above its top face y = 1, a fragment released over the
  // cube (x in [0, 1]) strikes it at t = sqrt(2 h / g), y = 1 (RK4 and the Hermite path are exact
  // for constant acceleration; the bisection locates the entry to 2^-50 of a step); one released
  // beside it falls past until t_max. summary.json counts the impacts under the surface's name.
  // The second run reads the same file in feet.
  const std::string stl = std::string(ICETRAJ_SOURCE_DIR) + "/tests/data/shapes/cube.stl";
  for (const bool feet : {false, true}) {
    const double unit = feet ? kFt : 1.0;
    const std::string surfaces = feet ? "{file: " + stl + ", length_unit: ft}" : stl;
    const std::string text = R"yaml(units: si
model: 6dof
flowfield: {type: uniform, velocity: [0, 0, 0]}
gravity: [0, -9.80665, 0]
fragment: {shape: square_plate, length: 0.01, thickness: 0.002}
aero: {model: none}
release: {position: [0, )yaml" + std::to_string(3.0 * unit) + ", " + std::to_string(0.45 * unit) + R"yaml(]}
integration: {dt: 1e-3, t_max: 1}
stop: {impact_surfaces: )yaml" + surfaces + R"yaml(}
monte_carlo:
  samples: 200
  seed: 7
  vary:
    release.position[0]: {uniform: [)yaml" + std::to_string(-0.5 * unit) + ", " + std::to_string(1.5 * unit) + R"yaml(]}
output: {trajectories: 0}
)yaml";
    const fs::path dir = freshDir(feet ? "surface_ft" : "surface_m");
    Case c = parseCase(text, "test.yaml");
    c.output.dir = (dir / "out").string();
    CampaignOptions o = memoryOnly(2, 64);
    o.write_outputs = true;
    const CampaignResult res = runCampaign(c, o);
    int over = 0;
    for (const SampleResult& r : res.samples) {
      const double x0 = r.varied.at(0) / unit;
      if (x0 > 1e-6 && x0 < 1 - 1e-6) {
        ++over;
        ASSERT_EQ(r.status, ik::Status::Impact) << "x0 " << x0 << (feet ? " ft" : " m");
        EXPECT_NEAR(r.t, std::sqrt(2 * 2.0 * unit / 9.80665), 1e-9);
        EXPECT_NEAR(r.position[1], 1.0 * unit, 1e-9);
        EXPECT_NEAR(r.position[0], r.varied[0], 1e-12);
      } else if (x0 < -1e-6 || x0 > 1 + 1e-6) {
        EXPECT_EQ(r.status, ik::Status::Timeout) << "x0 " << x0;
      }
    }
    EXPECT_GT(over, 60);
    const Json impacts = Json::parse(slurp(dir / "out" / "summary.json"))["impacts"];
    EXPECT_EQ(impacts["samples"], 200) << impacts;
    EXPECT_EQ(impacts["unassigned"], 0) << impacts;
    ASSERT_EQ(impacts["boundaries"].size(), 1u) << impacts;
    EXPECT_EQ(impacts["boundaries"][0]["name"], "cube");
    EXPECT_EQ(impacts["boundaries"][0]["impacts"], over);
  }
  // A release point inside the wall is refused up front; a mesh flowfield takes no surfaces.
  const std::string inside = R"yaml(units: si
model: 6dof
flowfield: {type: uniform, velocity: [0, 0, 0]}
fragment: {shape: square_plate, length: 0.01, thickness: 0.002}
aero: {model: none}
release: {position: [0.5, 0.5, 0.5]}
integration: {dt: 1e-3, t_max: 1}
stop: {impact_surfaces: )yaml" + stl + R"yaml(}
monte_carlo: {samples: 1, seed: 1}
)yaml";
  try {
    runCampaign(parseCase(inside, "test.yaml"), memoryOnly());
    ADD_FAILURE() << "a release point inside the surface was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inside a wall"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cube.stl"), std::string::npos) << e.what();
  }
}


// ---- damage criteria (targets[].criteria) ---------------------------------------------------

namespace {
// Vacuum drop onto a strip (stripMc) with the plate size and the speed varied, so that mass and
// kinetic energy vary from hit to hit, and three criteria on the strip.
std::string criteriaMc(int samples, const std::string& stop_when = "") {
  std::string text = stripMc(samples, "random", stop_when, 3);
  const std::string strip = "    circle: {center: [10, 0.3, 0], diameter: 0.6}\n";
  text.replace(text.find(strip), strip.size(), strip + R"yaml(    criteria:
      - {name: heavy, mass: ">= 150 g"}
      - {name: damaging, kinetic_energy: ">= 30 J", mass: "> 0.12 kg"}
      - {name: slow, speed: "< 20 m/s", momentum: ">= 1.5 kg m/s"}
)yaml");
  const std::string vary = "    release.velocity[0]: {uniform: [19, 21]}\n";
  text.replace(text.find(vary), vary.size(),
               "    release.velocity[0]: {uniform: [14, 26]}\n    fragment.length: {uniform: [0.08, 0.16]}\n");
  return text;
}

/// samples.csv as columns of text by name, and the column names in order.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t col(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return static_cast<std::size_t>(it - header.begin());
  }
};

CsvTable readTable(const fs::path& p) {
  CsvTable t;
  std::ifstream in(p);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    for (std::size_t a = 0, b; a <= line.size(); a = b + 1) {
      b = std::min(line.find(',', a), line.size());
      f.push_back(line.substr(a, b - a));
    }
    if (first) t.header = f;
    else t.rows.push_back(f);
    first = false;
  }
  return t;
}
}  // namespace

TEST(CampaignCriteria, TalliesMatchADirectCountOverSamplesCsv) {
  const fs::path d = freshDir("criteria_tally");
  const int n = 4000;
  runCampaign(parseCase(criteriaMc(n), "t.yaml"), writing(d, 2, 256));
  const CsvTable t = readTable(d / "samples.csv");
  ASSERT_EQ(t.rows.size(), std::size_t(n));
  // The criterion columns come right after the target columns.
  const std::size_t high = t.col("high");
  EXPECT_EQ(t.header[high + 1], "strip.heavy");
  EXPECT_EQ(t.header[high + 2], "strip.damaging");
  EXPECT_EQ(t.header[high + 3], "strip.slow");
  EXPECT_EQ(t.header[high + 4], "reason");
  const Json summary = Json::parse(slurp(d / "summary.json"));
  const Json& crit = summary["targets"][0]["criteria"];
  ASSERT_EQ(crit.size(), 3u) << summary["targets"][0];
  EXPECT_FALSE(summary["targets"][1].contains("criteria"));
  // Each criterion judged again from the row's own columns, counted directly.
  auto num = [&](const std::vector<std::string>& r, const char* c) { return std::stod(r[t.col(c)]); };
  std::int64_t hits = 0, counts[3] = {0, 0, 0};
  for (const auto& r : t.rows) {
    const bool hit = r[t.col("strip")] == "1";
    const double m = num(r, "mass"), ke = num(r, "kinetic_energy");
    const double speed = std::sqrt(num(r, "u") * num(r, "u") + num(r, "v") * num(r, "v") + num(r, "w") * num(r, "w"));
    const bool expect[3] = {hit && m >= 0.15, hit && ke >= 30 && m > 0.12, hit && speed < 20 && m * speed >= 1.5};
    const char* names[3] = {"strip.heavy", "strip.damaging", "strip.slow"};
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(r[t.col(names[k])], expect[k] ? "1" : "0") << names[k] << " row " << r[0];
      counts[k] += expect[k];
    }
    hits += hit;
  }
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(crit[k]["name"].get<std::string>());
    EXPECT_EQ(crit[k]["count"], counts[k]);
    EXPECT_EQ(crit[k]["hits"], hits);
    EXPECT_EQ(crit[k]["samples"], n);
    EXPECT_GT(counts[k], 20);  // each criterion splits the hits
    EXPECT_LT(counts[k], hits);
    EXPECT_DOUBLE_EQ(crit[k]["probability"].get<double>(), double(counts[k]) / n);
    const Interval ci = wilson95(counts[k], n), cc = wilson95(counts[k], hits);
    EXPECT_EQ(crit[k]["ci95"][0].get<double>(), ci.lo);
    EXPECT_EQ(crit[k]["ci95"][1].get<double>(), ci.hi);
    EXPECT_DOUBLE_EQ(crit[k]["conditional_probability"].get<double>(), double(counts[k]) / double(hits));
    EXPECT_EQ(crit[k]["conditional_ci95"][0].get<double>(), cc.lo);
  }
  EXPECT_EQ(crit[1]["conditions"]["kinetic_energy"], ">= 30 J");
  EXPECT_EQ(crit[1]["conditions"]["mass"], "> 0.12 kg");
  // exceedance.csv against a direct count over the rows; P(X > x | hit) P(hit) = P(X > x and hit).
  const CsvTable e = readTable(d / "exceedance.csv");
  ASSERT_GT(e.rows.size(), 100u);
  std::map<std::string, std::int64_t> last;
  for (const auto& r : e.rows) {
    ASSERT_EQ(r[0], "strip");
    const std::string& q = r[1];
    const double x = std::stod(r[2]);
    std::int64_t direct = 0;
    for (const auto& s : t.rows) direct += s[t.col("strip")] == "1" && num(s, q.c_str()) > x;
    ASSERT_EQ(std::stoll(r[3]), direct) << q << " x " << x;
    if (last.count(q)) {
      EXPECT_LT(direct, last[q]) << "not decreasing";
    }
    last[q] = direct;
    EXPECT_DOUBLE_EQ(std::stod(r[4]), double(direct) / n);
    EXPECT_NEAR(std::stod(r[5]) * double(hits) / n, std::stod(r[4]), 1e-15);
  }
  EXPECT_EQ(last["kinetic_energy"], 0);
  EXPECT_EQ(last["mass"], 0);
}

TEST(CampaignCriteria, SameOutputsWhateverThreadsAndBatchSize) {
  const Case c = parseCase(criteriaMc(3000), "t.yaml");
  const fs::path a = freshDir("criteria_threads_a"), b = freshDir("criteria_threads_b");
  runCampaign(c, writing(a, 1, 64));
  runCampaign(c, writing(b, 2, 1000));
  ASSERT_TRUE(fs::exists(a / "exceedance.csv"));
  const auto oa = outputsOf(a), ob = outputsOf(b);
  for (const char* f : {"samples.csv", "exceedance.csv", "footprint.csv"}) EXPECT_TRUE(oa.at(f) == ob.at(f)) << f;
  // summary.json differs only in the thread count (and the lines outputsOf drops).
  Json sa = Json::parse(oa.at("summary.json")), sb = Json::parse(ob.at("summary.json"));
  sa.erase("threads");
  sb.erase("threads");
  EXPECT_EQ(sa, sb);
}

TEST(CampaignCriteria, StopWhenOnACriterionJudgesItsOwnInterval) {
  const int n = 20000;
  const std::int64_t chunk = chunkSize(n);
  const CampaignResult full = runCampaign(parseCase(criteriaMc(n), "t.yaml"), memoryOnly(2, 256));
  ASSERT_EQ(full.samples[0].criteria.size(), 3u);
  // The first chunk boundary where P(strip and damaging)'s half-width is below 0.006.
  std::int64_t count = 0, expect = n;
  for (std::int64_t i = 0; i < n; ++i) {
    count += full.samples[static_cast<std::size_t>(i)].criteria[1];
    if (((i + 1) % chunk == 0) && wilsonHalfWidth(count, i + 1) < 0.006) {
      expect = i + 1;
      break;
    }
  }
  ASSERT_LT(expect, n);
  const std::int64_t on_hits = firstStop(full, 0, 0.006, chunk);
  EXPECT_NE(expect, on_hits) << "the criterion's rule must differ from the target's to tell them apart";
  const Case c = parseCase(criteriaMc(n, "  stop_when: {target: strip, criterion: damaging, ci_halfwidth: 0.006}\n"), "t.yaml");
  for (const auto& [threads, batch] : {std::pair{1, 64}, std::pair{2, 4096}}) {
    const CampaignResult r = runCampaign(c, memoryOnly(threads, static_cast<std::size_t>(batch)));
    EXPECT_TRUE(r.stopped_early);
    ASSERT_EQ(static_cast<std::int64_t>(r.samples.size()), expect) << threads << " threads";
    EXPECT_LT(r.stop_ci_halfwidth, 0.006);
  }
  const fs::path d = freshDir("criteria_stop_summary");
  runCampaign(c, writing(d, 2, 256));
  const Json sw = Json::parse(slurp(d / "summary.json"))["stop_when"];
  EXPECT_EQ(sw["criterion"], "damaging");
  EXPECT_EQ(sw["samples_at_stop"], expect);
  EXPECT_LT(sw["achieved_ci_halfwidth"].get<double>(), 0.006);
  // An unknown criterion is refused before anything runs.
  EXPECT_THROW(parseCase(criteriaMc(n, "  stop_when: {target: strip, criterion: nothing, ci_halfwidth: 0.006}\n"), "t.yaml"),
               InputError);
}

TEST(CampaignCriteria, ResumeWritesTheSameOutputs) {
  for (const std::string& stop : {std::string(), std::string("  stop_when: {target: strip, criterion: heavy, ci_halfwidth: 0.008}\n")}) {
    SCOPED_TRACE(stop);
    const Case c = parseCase(criteriaMc(20000, stop), "t.yaml");
    const fs::path ref = freshDir("criteria_resume_ref"), cut = freshDir("criteria_resume_cut");
    const CampaignResult full = runCampaign(c, writing(ref, 2, 256));
    EXPECT_EQ(full.stopped_early, !stop.empty());
    const std::int64_t chunk = chunkSize(20000);
    for (const std::int64_t rows : {std::int64_t{2}, chunk + 5, 3 * chunk}) {
      runCampaign(c, writing(cut, 1, 64));
      interrupt(cut, rows, rows);
      fs::remove(cut / "exceedance.csv");
      CampaignOptions o = writing(cut, 2, 512);
      o.resume = true;
      const CampaignResult r = runCampaign(c, o);
      EXPECT_EQ(r.resumed_from, rows);
      EXPECT_EQ(r.samples.size(), full.samples.size());
      expectSameOutputs(ref, cut);
    }
  }
}

}  // namespace
}  // namespace icetraj::io

// ---- release.region -------------------------------------------------------------------------

namespace icetraj::io {
namespace {

/// kSquareMc shed from a segment of the x-y plane (3dof: the in-plane normal z x t), 0.05 ft off
/// it, the plate along it.
std::string squareMcOnSegment(const char* sampling) {
  std::string t = kSquareMc;
  const std::string pos = "  position: [-0.3 ft, 0.4 ft, 0]\n";
  t.replace(t.find(pos), pos.size(),
            "  region: {segment: [[-0.5 ft, 0.3 ft, 0], [-0.1 ft, 0.6 ft, 0]], standoff: 0.05 ft, orientation: surface}\n");
  const std::string seed = "  seed: 7\n";
  t.replace(t.find(seed), seed.size(), seed + "  sampling: " + sampling + "\n");
  return t;
}

}  // namespace

TEST(CampaignRegion, PointsLieOnTheRegionStratifiedAndTheSameWhateverThreadsAndBatch) {
  for (const char* sampling : {"random", "lhs", "sobol"}) {
    SCOPED_TRACE(sampling);
    const Case c = parseCase(squareMcOnSegment(sampling), "t.yaml");
    const CampaignResult ref = runCampaign(c, memoryOnly(1, 64));
    ASSERT_EQ(ref.samples.size(), 400u);
    const Vec3 a{-0.5 * kFt, 0.3 * kFt, 0}, b{-0.1 * kFt, 0.6 * kFt, 0};
    const Vec3 d = kernel::sub(b, a);
    const Vec3 n = kernel::unit(Vec3{-d[1], d[0], 0});  // z x t
    std::vector<int> strata(400, 0);
    for (const SampleResult& r : ref.samples) {
      ASSERT_EQ(r.release.size(), 3u);
      const Vec3 p = kernel::sub({r.release[0], r.release[1], r.release[2]}, kernel::scale(n, 0.05 * kFt));
      const double s = kernel::dot(kernel::sub(p, a), d) / kernel::dot(d, d);
      EXPECT_NEAR(kernel::norm(kernel::sub(p, kernel::add(a, kernel::scale(d, s)))), 0, 1e-12);  // standoff along n
      ASSERT_GE(s, 0);
      ASSERT_LE(s, 1);
      ++strata[std::min(399, int(s * 400))];
    }
    // LHS keeps one point per stratum of the segment (the region's deviate is a design dimension).
    if (std::string(sampling) == "lhs") {
      EXPECT_EQ(std::count(strata.begin(), strata.end(), 1), 400);
    }
    for (const auto& [threads, batch] : {std::pair{2, std::size_t{7}}, std::pair{2, std::size_t{1024}}}) {
      const CampaignResult r = runCampaign(c, memoryOnly(threads, batch));
      for (std::size_t i = 0; i < r.samples.size(); ++i) {
        ASSERT_TRUE(sameSample(r.samples[i], ref.samples[i]));
        ASSERT_EQ(r.samples[i].release, ref.samples[i].release) << i;
      }
    }
  }
}

TEST(CampaignRegion, SamplesCsvHasTheReleasePointAndResumeReadsItBack) {
  const Case c = parseCase(squareMcOnSegment("lhs"), "t.yaml");
  const fs::path ref = freshDir("region_ref"), cut = freshDir("region_cut");
  runCampaign(c, writing(ref, 2, 64));
  const std::string csv = slurp(ref / "samples.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')).substr(csv.find("status")),
            "status,t,x,y,z,u,v,w,speed_rel,kinetic_energy,mass,engine_inlet,x0,y0,z0,reason");
  runCampaign(c, writing(cut, 1, 33));
  interrupt(cut, 123, 100);
  CampaignOptions o = writing(cut, 2, 512);
  o.resume = true;
  EXPECT_EQ(runCampaign(c, o).resumed_from, 123);
  expectSameOutputs(ref, cut);
  // The summary's case echo gives the region.
  const Json s = Json::parse(slurp(ref / "summary.json"));
  EXPECT_EQ(s["case"]["release"]["region"]["orientation"], "surface");
  EXPECT_EQ(s["case"]["release"]["region"]["segment"].size(), 2u);
}

}  // namespace icetraj::io

namespace icetraj::io {

// A boundary region of a 2-D mesh: the wall y = -1 (line faces, uniform by length), 0.05 off it
// into the air (+y), the same bits whatever the threads and batch, and the face column.
TEST(CampaignRegion, OnA2DMeshWallWithTheFaceColumn) {
  const fs::path dir = freshDir("region_mesh2d");
  mesh::RawMesh raw = mesh::planarMesh(40, 20, {-1, -1, 0}, {3, 1, 0}, 0.0, 3);
  const double a[3] = {60, 0, 0};
  const double G[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  mesh::addLinearField(raw, "U", 3, a, G, false);
  writeVtu((dir / "field.vtu").string(), raw);
  const std::string text = "units: si\nmodel: 3dof\nflowfield: {type: mesh, file: " + (dir / "field.vtu").string() +
                           R"yaml(, outside: stop}
gravity: [0, 0, 0]
fragment: {shape: square_plate, length: 0.05, thickness: 0.005}
aero: {model: flat_plate_empirical}
release:
  region: {boundary: wall, box: {min: [0, -2, -1], max: [2, 0, 1]}, standoff: 0.05, orientation: surface}
integration: {dt: 1e-3, t_max: 2}
stop: {plane: {axis: x, at: 2.9}}
targets: [{name: strip, circle: {center: [2.9, -0.9, 0], diameter: 0.2}}]
monte_carlo: {samples: 400, seed: 3, sampling: lhs}
output: {trajectories: 0, plots: false, dir: )yaml" + (dir / "out").string() + "}\n";
  const Case c = parseCase(text, (dir / "case.yaml").string());
  const CampaignResult ref = runCampaign(c, memoryOnly(1, 16));
  ASSERT_EQ(ref.samples.size(), 400u);
  std::vector<int> strata(400, 0);
  for (const auto& r : ref.samples) {
    ASSERT_EQ(r.release.size(), 4u);
    EXPECT_NEAR(r.release[1], -1 + 0.05, 1e-12);  // the standoff along the wall's air-side normal
    // Faces whose centroid is in the box: x from 0 to 2 (mesh spacing 0.1, centroids at 0.05 + 0.1 k).
    ASSERT_GE(r.release[0], 0.0);
    ASSERT_LE(r.release[0], 2.0);
    ASSERT_EQ(r.release[3], std::floor(r.release[3]));
    ++strata[std::min(399, int(r.release[0] / 2 * 400))];
  }
  EXPECT_EQ(std::count(strata.begin(), strata.end(), 1), 400);  // LHS: one point per 400th of the length
  int crossed = 0;
  for (const auto& r : ref.samples) crossed += r.status == ik::Status::Crossed;
  EXPECT_GT(crossed, 300);  // the air carries most plates downstream (a meaningful comparison)
  for (const auto& cf : {std::pair<int, std::size_t>{2, 16}, {2, 1024}}) {
    const CampaignResult r = runCampaign(c, memoryOnly(cf.first, cf.second));
    for (std::size_t i = 0; i < r.samples.size(); ++i) {
      ASSERT_TRUE(sameSample(r.samples[i], ref.samples[i]));
      ASSERT_EQ(r.samples[i].release, ref.samples[i].release) << i;
    }
  }
  runCampaign(c, writing(dir / "out", 2, 64));
  const std::string csv = slurp(dir / "out" / "samples.csv");
  EXPECT_NE(csv.substr(0, csv.find('\n')).find(",strip,x0,y0,z0,face,reason"), std::string::npos);
}

}  // namespace icetraj::io
