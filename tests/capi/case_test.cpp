// The C API's cases and campaigns (icetraj.h): a case file with keys set from outside, run in
// memory or into a folder, its columns bit for bit what icetraj-batch writes for the same case.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "capi_test_util.hpp"

namespace icetraj::capi_test {
namespace {

namespace fs = std::filesystem;

/// samples.csv's numeric columns by name ("status" as the ICETRAJ_LANE_* code), read exactly.
std::map<std::string, std::vector<double>> readSamplesCsv(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) names.push_back(line);
  const std::map<std::string, double> codes = {{"active", 0},  {"crossed", 1}, {"impact", 2},
                                               {"left_domain", 3}, {"timeout", 4}, {"failed", 5}};
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string field;
    for (const std::string& name : names) {
      std::getline(ss, field, ',');
      if (name == "reason") continue;
      cols[name].push_back(name == "status" ? codes.at(field) : std::strtod(field.c_str(), nullptr));
    }
  }
  return cols;
}

/// Every numeric column of the result equals the file's, bit for bit.
void expectSameColumns(const icetraj_result* r, const std::map<std::string, std::vector<double>>& csv) {
  std::int64_t samples = 0;
  int columns = 0;
  ICETRAJ_ASSERT_OK(icetraj_result_size(r, &samples, &columns));
  ASSERT_EQ(std::size_t(columns), csv.size() + 1);  // (and "reason")
  for (int c = 0; c < columns; ++c) {
    const char* name = nullptr;
    ICETRAJ_ASSERT_OK(icetraj_result_column_name(r, c, &name));
    if (std::string(name) == "reason") continue;
    const std::vector<double>& want = csv.at(name);
    ASSERT_EQ(std::int64_t(want.size()), samples) << name;
    std::vector<double> got(static_cast<std::size_t>(samples));
    ICETRAJ_ASSERT_OK(icetraj_result_column(r, name, got.data(), samples));
    for (std::size_t i = 0; i < got.size(); ++i)
      ASSERT_EQ(std::memcmp(&got[i], &want[i], sizeof(double)), 0) << name << " sample " << i << ": " << got[i]
                                                                   << " vs " << want[i];
  }
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(ICETRAJ_BINARY_DIR) / "capi_tests" / name;
  fs::remove_all(p);
  return p;
}

// The same case and seed: icetraj_run gives every sample bit for bit what icetraj-batch writes,
// in memory and into a folder (a uniform-flow campaign and a mesh one).
TEST(CapiCase, RunGivesTheSamplesIcetrajBatchWrites) {
  // (wing_iced_damage: its criterion columns, engine_inlet.damaging, ...; region_mesh_wall:
  // release.region's columns x0, y0, z0 and face)
  for (const char* name : {"cases/uniform_2d_square_mc.yaml", "cases/smoke/mesh_6dof_mc.yaml",
                           "cases/wing_iced_damage.yaml", "cases/smoke/region_mesh_wall.yaml"}) {
    const std::string path = std::string(ICETRAJ_SOURCE_DIR) + "/" + name;
    const fs::path cli = scratch(fs::path(name).stem().string() + "_cli");
    const std::string cmd = std::string("\"") + ICETRAJ_BATCH_EXE + "\" \"" + path +
                            "\" --samples 600 --no-plots --quiet --out \"" + cli.string() + "\"";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    icetraj_case* c = nullptr;
    ICETRAJ_ASSERT_OK(icetraj_case_load(path.c_str(), &c));
    ICETRAJ_ASSERT_OK(icetraj_case_set(c, "monte_carlo.samples", "600"));
    icetraj_result* in_memory = nullptr;
    ICETRAJ_ASSERT_OK(icetraj_run(c, nullptr, 2, &in_memory));
    expectSameColumns(in_memory, readSamplesCsv(cli / "samples.csv"));
    const char* summary = nullptr;
    ICETRAJ_ASSERT_OK(icetraj_result_summary_json(in_memory, &summary));
    EXPECT_NE(std::string(summary).find("\"samples\": 600"), std::string::npos) << summary;
    const fs::path out = scratch(fs::path(name).stem().string() + "_api");
    icetraj_result* written = nullptr;
    ICETRAJ_ASSERT_OK(icetraj_run(c, out.string().c_str(), 1, &written));
    EXPECT_TRUE(fs::exists(out / "summary.json"));
    expectSameColumns(written, readSamplesCsv(out / "samples.csv"));
    icetraj_result_free(written);
    icetraj_result_free(in_memory);
    icetraj_case_free(c);
  }
}

TEST(CapiCase, ProbabilityAndTheReasonColumn) {
  icetraj_case* c = nullptr;
  const std::string path = std::string(ICETRAJ_SOURCE_DIR) + "/cases/uniform_2d_square_mc.yaml";
  ICETRAJ_ASSERT_OK(icetraj_case_load(path.c_str(), &c));
  ICETRAJ_ASSERT_OK(icetraj_case_set(c, "monte_carlo.samples", "400"));
  icetraj_result* r = nullptr;
  ICETRAJ_ASSERT_OK(icetraj_run(c, nullptr, 0, &r));
  std::vector<double> hit(400);
  ICETRAJ_ASSERT_OK(icetraj_result_column(r, "engine_inlet", hit.data(), 400));
  double hits = 0;
  for (double h : hit) hits += h;
  double p = -1, low = -1, high = -1;
  ICETRAJ_ASSERT_OK(icetraj_result_probability(r, "engine_inlet", &p, &low, &high));
  EXPECT_EQ(p, hits / 400);
  EXPECT_LT(low, p);
  EXPECT_GT(high, p);
  EXPECT_EQ(icetraj_result_probability(r, "wing", &p, nullptr, nullptr), ICETRAJ_ERROR_INPUT);
  EXPECT_NE(std::string(icetraj_last_error()).find("targets: engine_inlet"), std::string::npos) << icetraj_last_error();
  EXPECT_EQ(icetraj_result_column(r, "reason", hit.data(), 400), ICETRAJ_ERROR_INPUT);
  EXPECT_EQ(icetraj_result_column(r, "x", hit.data(), 399), ICETRAJ_ERROR_INPUT);
  EXPECT_EQ(icetraj_result_column(r, "height", hit.data(), 400), ICETRAJ_ERROR_INPUT);
  const char* reason = nullptr;
  ICETRAJ_ASSERT_OK(icetraj_result_reason(r, 3, &reason));
  EXPECT_STREQ(reason, "");
  EXPECT_EQ(icetraj_result_reason(r, 400, &reason), ICETRAJ_ERROR_INPUT);
  icetraj_result_free(r);
  icetraj_case_free(c);
}

TEST(CapiCase, AKeySetWrongLeavesTheCaseAsItWas) {
  const std::string yaml =
      "schema: 1\nname: falling sphere\nunits: si\nmodel: 3dof\natmosphere: {pressure_altitude: 0 m}\n"
      "flowfield: {type: uniform, velocity: [10 m/s, 0, 0]}\n"
      "fragment: {shape: square_plate, length: 0.05 m, thickness: 0.003 m}\n"
      "aero: {model: sphere_drag}\nrelease: {position: [0, 0, 0]}\n"
      "integration: {dt: 1e-3 s, t_max: 0.5 s}\n";
  icetraj_case* c = nullptr;
  ICETRAJ_ASSERT_OK(icetraj_case_from_yaml(yaml.c_str(), nullptr, &c));
  const char* json = nullptr;
  ICETRAJ_ASSERT_OK(icetraj_case_json(c, &json));
  const std::string before = json;
  EXPECT_EQ(icetraj_case_set(c, "fragment.thickness", "-1 in"), ICETRAJ_ERROR_INPUT);
  EXPECT_NE(std::string(icetraj_last_error()).find("fragment.thickness"), std::string::npos) << icetraj_last_error();
  ICETRAJ_ASSERT_OK(icetraj_case_json(c, &json));
  EXPECT_EQ(before, json);
  ICETRAJ_ASSERT_OK(icetraj_case_set(c, "fragment.thickness", "0.25 in"));
  ICETRAJ_ASSERT_OK(icetraj_case_json(c, &json));
  EXPECT_NE(std::string(json).find("0.00635"), std::string::npos) << json;
  icetraj_result* r = nullptr;
  ICETRAJ_ASSERT_OK(icetraj_run(c, nullptr, 1, &r));
  std::int64_t samples = 0;
  ICETRAJ_ASSERT_OK(icetraj_result_size(r, &samples, nullptr));
  EXPECT_EQ(samples, 1);  // a single trajectory
  icetraj_result_free(r);
  icetraj_case_free(c);
  EXPECT_EQ(icetraj_case_from_yaml("schema: 1\nmodel: 9dof\n", nullptr, &c), ICETRAJ_ERROR_INPUT);
  EXPECT_EQ(c, nullptr);
}

}  // namespace
}  // namespace icetraj::capi_test
