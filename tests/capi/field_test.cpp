// The C API's flowfields (icetraj.h): built from the host's arrays, sampled at its points with its
// own cell numbers, the solution replaced in place, uniform fields, files.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "capi_test_util.hpp"

namespace icetraj::capi_test {
namespace {

const double kA[3] = {12.0, -1.0, 0.5};
const double kG[3][3] = {{3, -2, 1}, {0.5, 1, -4}, {-1, 2, 2}};

TEST(CapiField, ABoxFromTheHostsArraysSamplesItsLinearField) {
  const HexBox box(4, 2.0);
  icetraj_field* f = buildBox(box, box.linearVelocity(kA, kG));
  ASSERT_NE(f, nullptr);
  std::int64_t nodes = 0, cells = 0;
  int boundaries = 0;
  ICETRAJ_EXPECT_OK(icetraj_field_size(f, &nodes, &cells, &boundaries));
  EXPECT_EQ(nodes, 125);
  EXPECT_EQ(cells, 64);
  EXPECT_EQ(boundaries, 2);
  const char* name = nullptr;
  ICETRAJ_EXPECT_OK(icetraj_field_boundary_name(f, 0, &name));
  EXPECT_STREQ(name, "floor");
  // the centre of each of the host's cells: that cell, by the host's number
  std::vector<double> xyz, uvw(3 * 64);
  std::vector<std::int64_t> cell(64, -7);
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) xyz.insert(xyz.end(), {0.5 * i + 0.25, 0.5 * j + 0.25, 0.5 * k + 0.25});
  ICETRAJ_ASSERT_OK(icetraj_field_sample(f, 64, xyz.data(), uvw.data(), cell.data()));
  for (int c = 0; c < 64; ++c) {
    EXPECT_EQ(cell[std::size_t(c)], c);
    for (int a = 0; a < 3; ++a) {
      const double* p = &xyz[3 * std::size_t(c)];
      EXPECT_NEAR(uvw[3 * std::size_t(c) + std::size_t(a)], kA[a] + kG[a][0] * p[0] + kG[a][1] * p[1] + kG[a][2] * p[2],
                  1e-11);
    }
  }
  icetraj_field_free(f);
}

TEST(CapiField, OutsideIsNaNOrTheFreestreamAndNoCell) {
  const HexBox box(3, 1.0);
  const double freestream[3] = {40, 0, 1};
  for (int policy : {ICETRAJ_OUTSIDE_STOP, ICETRAJ_OUTSIDE_FREESTREAM}) {
    icetraj_field* f = buildBox(box, box.linearVelocity(kA, kG), true, policy, freestream);
    ASSERT_NE(f, nullptr);
    const double xyz[9] = {0.5, 0.5, 0.5, 2.0, 0.5, 0.5, 0.5, 0.5, -1.0};  // inside, beyond x, under the floor
    double uvw[9];
    std::int64_t cell[3];
    ICETRAJ_ASSERT_OK(icetraj_field_sample(f, 3, xyz, uvw, cell));
    EXPECT_GE(cell[0], 0);
    EXPECT_EQ(cell[1], -1);
    EXPECT_EQ(cell[2], -1);
    if (policy == ICETRAJ_OUTSIDE_STOP) {
      EXPECT_TRUE(std::isnan(uvw[3]));
    } else {
      EXPECT_EQ(uvw[3], 40.0);
      EXPECT_EQ(uvw[5], 1.0);
    }
    EXPECT_TRUE(std::isnan(uvw[6]));  // behind the wall: no air
    ICETRAJ_EXPECT_OK(icetraj_field_sample(f, 3, xyz, uvw, nullptr));  // (cells not asked for)
    icetraj_field_free(f);
  }
}

TEST(CapiField, SetVelocityReplacesTheSolutionInPlace) {
  const HexBox box(3, 1.0);
  icetraj_field* f = buildBox(box, box.linearVelocity(kA, kG));
  ASSERT_NE(f, nullptr);
  const double b[3] = {-5, 2, 7};
  const double H[3][3] = {{1, 0, 0}, {0, -1, 0}, {0.5, 0, 2}};
  const std::vector<double> u = box.linearVelocity(b, H);
  ICETRAJ_ASSERT_OK(icetraj_field_set_velocity(f, box.nodes(), u.data()));
  const double p[3] = {0.3, 0.6, 0.2};
  double uvw[3];
  ICETRAJ_ASSERT_OK(icetraj_field_sample(f, 1, p, uvw, nullptr));
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(uvw[a], b[a] + H[a][0] * p[0] + H[a][1] * p[1] + H[a][2] * p[2], 1e-12);
  std::vector<double> rho(std::size_t(box.nodes()), 0.8);
  ICETRAJ_EXPECT_OK(icetraj_field_set_density(f, box.nodes(), rho.data()));
  icetraj_field_free(f);
}

TEST(CapiField, AUniformFieldAndItsNewVelocity) {
  const double u[3] = {3, 4, 5};
  icetraj_field* f = nullptr;
  ICETRAJ_ASSERT_OK(icetraj_field_uniform(u, &f));
  std::int64_t nodes = -1;
  ICETRAJ_EXPECT_OK(icetraj_field_size(f, &nodes, nullptr, nullptr));
  EXPECT_EQ(nodes, 0);
  const double p[6] = {1e6, 0, 0, -3, 2, 1};
  double uvw[6];
  std::int64_t cell[2];
  ICETRAJ_ASSERT_OK(icetraj_field_sample(f, 2, p, uvw, cell));
  EXPECT_EQ(uvw[4], 4.0);
  EXPECT_EQ(cell[0], -1);
  const double w[3] = {-1, 0, 0};
  ICETRAJ_ASSERT_OK(icetraj_field_set_velocity(f, 1, w));
  ICETRAJ_ASSERT_OK(icetraj_field_sample(f, 2, p, uvw, cell));
  EXPECT_EQ(uvw[3], -1.0);
  const double rho = 1.0;
  EXPECT_EQ(icetraj_field_set_density(f, 1, &rho), ICETRAJ_ERROR_STATE);
  icetraj_field_free(f);
}

TEST(CapiField, AFileAnyReaderTakes) {
  icetraj_field* f = nullptr;
  const std::string path = std::string(ICETRAJ_SOURCE_DIR) + "/tests/data/meshes/mixed_ascii.vtu";
  const icetraj_status s = icetraj_field_read(path.c_str(), nullptr, 1.0, 1.0, &f);
  ASSERT_EQ(s, ICETRAJ_OK) << icetraj_last_error();
  std::int64_t cells = 0;
  ICETRAJ_EXPECT_OK(icetraj_field_size(f, nullptr, &cells, nullptr));
  EXPECT_GT(cells, 0);
  icetraj_field_free(f);
  EXPECT_EQ(icetraj_field_read("/nonexistent/mesh.vtu", "U", 1.0, 1.0, &f), ICETRAJ_ERROR_INPUT);
  EXPECT_EQ(f, nullptr);
  EXPECT_NE(std::string(icetraj_last_error()).find("/nonexistent/mesh.vtu"), std::string::npos) << icetraj_last_error();
}

}  // namespace
}  // namespace icetraj::capi_test
