// The C API's batches (icetraj.h): stepping with the host, the same bits in host steps as in one
// call, a new velocity followed, and where lanes end (the boundary struck by name).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "capi_test_util.hpp"

namespace icetraj::capi_test {
namespace {

const char* kStates6[] = {"t", "x", "y", "z", "u", "v", "w", "q1", "q2", "q3", "q4", "p", "q", "r"};

/// Every 6-DOF state column of two batches, bit for bit.
void expectSameStates(const icetraj_batch* a, const icetraj_batch* b, std::int64_t n) {
  std::vector<double> x(static_cast<std::size_t>(n)), y(static_cast<std::size_t>(n));
  for (const char* s : kStates6) {
    ICETRAJ_ASSERT_OK(icetraj_batch_get_state(a, s, n, x.data()));
    ICETRAJ_ASSERT_OK(icetraj_batch_get_state(b, s, n, y.data()));
    for (std::int64_t i = 0; i < n; ++i)
      EXPECT_EQ(std::memcmp(&x[std::size_t(i)], &y[std::size_t(i)], sizeof(double)), 0)
          << s << " lane " << i << ": " << x[std::size_t(i)] << " vs " << y[std::size_t(i)];
  }
}

/// n 6-DOF square plates (1 cm, 1 mm of ice) released across the box, started.
icetraj_batch* plates(std::int64_t n) {
  icetraj_batch* b = nullptr;
  EXPECT_EQ(icetraj_batch_new(ICETRAJ_MODEL_6DOF, ICETRAJ_AERO_FLAT_PLATE_6DOF, n, &b), ICETRAJ_OK) << icetraj_last_error();
  const double g[3] = {0, 0, -9.80665};
  EXPECT_EQ(icetraj_batch_set_integration(b, 1e-4, 2.0, g, 1.225), ICETRAJ_OK) << icetraj_last_error();
  EXPECT_EQ(icetraj_batch_set_plate(b, ICETRAJ_SHAPE_SQUARE_PLATE, 0.01, 0, 0.001, 917), ICETRAJ_OK);
  std::vector<double> x(static_cast<std::size_t>(n)), y(static_cast<std::size_t>(n)), z(static_cast<std::size_t>(n), 0.8), q1(static_cast<std::size_t>(n)),
      q2(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) {
    x[std::size_t(i)] = 0.1 + 0.8 * double(i) / double(n);
    y[std::size_t(i)] = 0.5 + 0.3 * std::sin(double(i));
    q1[std::size_t(i)] = std::cos(0.1 * double(i));
    q2[std::size_t(i)] = std::sin(0.1 * double(i));
  }
  EXPECT_EQ(icetraj_batch_set_state(b, "x", n, x.data()), ICETRAJ_OK);
  EXPECT_EQ(icetraj_batch_set_state(b, "y", n, y.data()), ICETRAJ_OK);
  EXPECT_EQ(icetraj_batch_set_state(b, "z", n, z.data()), ICETRAJ_OK);
  EXPECT_EQ(icetraj_batch_set_state(b, "q1", n, q1.data()), ICETRAJ_OK);
  EXPECT_EQ(icetraj_batch_set_state(b, "q2", n, q2.data()), ICETRAJ_OK);
  EXPECT_EQ(icetraj_batch_start(b), ICETRAJ_OK) << icetraj_last_error();
  return b;
}

const double kA[3] = {3.0, 0.5, 0.2};
const double kG[3][3] = {{1, -2, 0.5}, {0.5, 1, -1}, {-1, 0.3, 0.2}};

TEST(CapiBatch, ADragFreeFallIsTheParabola) {
  const double zero[3] = {0, 0, 0};
  icetraj_field* still = nullptr;
  ICETRAJ_ASSERT_OK(icetraj_field_uniform(zero, &still));
  icetraj_batch* b = nullptr;
  const std::int64_t n = 5;
  ICETRAJ_ASSERT_OK(icetraj_batch_new(ICETRAJ_MODEL_3DOF, ICETRAJ_AERO_NONE, n, &b));
  const double u0[5] = {0, 1, 2, 3, 4}, v0[5] = {5, 0, -5, 10, 1};
  ICETRAJ_ASSERT_OK(icetraj_batch_set_state(b, "u", n, u0));
  ICETRAJ_ASSERT_OK(icetraj_batch_set_state(b, "v", n, v0));
  ICETRAJ_ASSERT_OK(icetraj_batch_start(b));
  // a host stepping at 1 ms, icetraj at 0.1 ms
  for (int k = 1; k <= 500; ++k) ICETRAJ_ASSERT_OK(icetraj_batch_advance(b, still, k * 1e-3));
  double t[5], x[5], y[5];
  ICETRAJ_ASSERT_OK(icetraj_batch_get_state(b, "t", n, t));
  ICETRAJ_ASSERT_OK(icetraj_batch_get_state(b, "x", n, x));
  ICETRAJ_ASSERT_OK(icetraj_batch_get_state(b, "y", n, y));
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(t[i], 0.5, 1e-12);
    EXPECT_NEAR(x[i], u0[i] * t[i], 1e-12);
    EXPECT_NEAR(y[i], v0[i] * t[i] - 0.5 * 9.80665 * t[i] * t[i], 1e-11);
  }
  icetraj_batch_free(b);
  icetraj_field_free(still);
}

TEST(CapiBatch, HostStepsGiveTheBitsOfOneCall) {
  const HexBox box(5, 1.0);
  icetraj_field* f = buildBox(box, box.linearVelocity(kA, kG));
  ASSERT_NE(f, nullptr);
  const std::int64_t n = 37;
  icetraj_batch *once = plates(n), *stepped = plates(n);
  ICETRAJ_ASSERT_OK(icetraj_batch_advance(once, f, 0.3));
  for (int k = 1; k <= 120; ++k) ICETRAJ_ASSERT_OK(icetraj_batch_advance(stepped, f, std::min(0.3, k * 2.7e-3)));
  expectSameStates(once, stepped, n);
  std::vector<std::int32_t> s1(static_cast<std::size_t>(n)), s2(static_cast<std::size_t>(n));
  ICETRAJ_ASSERT_OK(icetraj_batch_status(once, n, s1.data()));
  ICETRAJ_ASSERT_OK(icetraj_batch_status(stepped, n, s2.data()));
  EXPECT_EQ(s1, s2);
  icetraj_batch_free(once);
  icetraj_batch_free(stepped);
  icetraj_field_free(f);
}

// The host changes its velocity between two advances: the lanes follow the new air at once (the
// lane cache of the first part holds the old velocity of their cells), exactly as in a field
// built with the new velocity.
TEST(CapiBatch, ANewVelocityIsFollowedAtOnce) {
  const HexBox box(5, 1.0);
  const double b2[3] = {-2, 1, 0.5};
  const double H[3][3] = {{0.5, 0, 1}, {0, -0.5, 0}, {2, 0, 0}};
  const std::vector<double> u1 = box.linearVelocity(kA, kG), u2 = box.linearVelocity(b2, H);
  icetraj_field *f = buildBox(box, u1), *g = buildBox(box, u1), *h = buildBox(box, u2);
  ASSERT_TRUE(f && g && h);
  const std::int64_t n = 24;
  icetraj_batch *in_place = plates(n), *fresh = plates(n);
  ICETRAJ_ASSERT_OK(icetraj_batch_advance(in_place, f, 0.05));
  ICETRAJ_ASSERT_OK(icetraj_batch_advance(fresh, g, 0.05));
  ICETRAJ_ASSERT_OK(icetraj_field_set_velocity(f, box.nodes(), u2.data()));
  ICETRAJ_ASSERT_OK(icetraj_batch_advance(in_place, f, 0.1));
  ICETRAJ_ASSERT_OK(icetraj_batch_advance(fresh, h, 0.1));
  expectSameStates(in_place, fresh, n);
  for (icetraj_batch* b : {in_place, fresh}) icetraj_batch_free(b);
  for (icetraj_field* x : {f, g, h}) icetraj_field_free(x);
}

TEST(CapiBatch, AnImpactNamesTheWallAndLeavingTheMeshIsLeftDomain) {
  const HexBox box(4, 1.0);
  const std::vector<double> still(3 * std::size_t(box.nodes()), 0.0);
  icetraj_field* f = buildBox(box, still);
  ASSERT_NE(f, nullptr);
  icetraj_batch* b = nullptr;
  ICETRAJ_ASSERT_OK(icetraj_batch_new(ICETRAJ_MODEL_6DOF, ICETRAJ_AERO_NONE, 3, &b));  // (3-DOF: the x-y plane)
  const double g[3] = {0, 0, -9.80665};
  ICETRAJ_ASSERT_OK(icetraj_batch_set_integration(b, 1e-4, 2.0, g, 1.225));
  const double x[3] = {0.5, 0.5, 0.5}, z[3] = {0.2, 0.9, 0.5}, u[3] = {0, 0, 20}, y[3] = {0.5, 0.5, 0.5};
  ICETRAJ_ASSERT_OK(icetraj_batch_set_state(b, "x", 3, x));
  ICETRAJ_ASSERT_OK(icetraj_batch_set_state(b, "y", 3, y));
  ICETRAJ_ASSERT_OK(icetraj_batch_set_state(b, "z", 3, z));
  ICETRAJ_ASSERT_OK(icetraj_batch_set_state(b, "u", 3, u));  // lane 2 flies out through x = 1
  ICETRAJ_ASSERT_OK(icetraj_batch_start(b));
  EXPECT_EQ(icetraj_batch_event(b, 0, nullptr, nullptr, nullptr, nullptr), ICETRAJ_ERROR_STATE);  // still active
  for (int k = 1; k <= 100; ++k) ICETRAJ_ASSERT_OK(icetraj_batch_advance(b, f, k * 0.01));
  std::int32_t status[3];
  ICETRAJ_ASSERT_OK(icetraj_batch_status(b, 3, status));
  EXPECT_EQ(status[0], ICETRAJ_LANE_IMPACT);
  EXPECT_EQ(status[1], ICETRAJ_LANE_IMPACT);
  EXPECT_EQ(status[2], ICETRAJ_LANE_LEFT_DOMAIN);
  double t, p[3], v[3];
  const char* wall = nullptr;
  ICETRAJ_ASSERT_OK(icetraj_batch_event(b, 1, &t, p, v, &wall));
  ASSERT_NE(wall, nullptr);
  EXPECT_STREQ(wall, "floor");
  EXPECT_NEAR(t, std::sqrt(2 * 0.9 / 9.80665), 1e-6);
  EXPECT_NEAR(p[2], 0.0, 1e-6);
  EXPECT_NEAR(v[2], -9.80665 * t, 1e-5);
  ICETRAJ_ASSERT_OK(icetraj_batch_event(b, 2, &t, p, v, &wall));
  EXPECT_EQ(wall, nullptr);
  EXPECT_NEAR(p[0], 1.0, 1e-6);
  icetraj_batch_free(b);
  icetraj_field_free(f);
}

TEST(CapiBatch, AStopPlaneEndsLanesCrossed) {
  const double air[3] = {30, 0, 0};
  icetraj_field* f = nullptr;
  ICETRAJ_ASSERT_OK(icetraj_field_uniform(air, &f));
  icetraj_batch* b = nullptr;
  ICETRAJ_ASSERT_OK(icetraj_batch_new(ICETRAJ_MODEL_4DOF, ICETRAJ_AERO_FLAT_PLATE_EMPIRICAL, 4, &b));
  ICETRAJ_ASSERT_OK(icetraj_batch_set_plate(b, ICETRAJ_SHAPE_RECTANGULAR_PLATE, 0.05, 0.03, 0.004, 917));
  const double point[3] = {2, 0, 0}, normal[3] = {1, 0, 0};
  ICETRAJ_ASSERT_OK(icetraj_batch_set_stop_plane(b, point, normal));
  const double delta[4] = {0.1, 0.5, 1.0, 2.0};
  ICETRAJ_ASSERT_OK(icetraj_batch_set_state(b, "delta", 4, delta));
  ICETRAJ_ASSERT_OK(icetraj_batch_start(b));
  double mass[4];
  EXPECT_EQ(icetraj_batch_get_state(b, "mass", 4, mass), ICETRAJ_ERROR_INPUT);  // (a parameter, not a state)
  ICETRAJ_ASSERT_OK(icetraj_batch_advance(b, f, 5.0));
  std::int32_t status[4];
  ICETRAJ_ASSERT_OK(icetraj_batch_status(b, 4, status));
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(status[i], ICETRAJ_LANE_CROSSED) << i;
    double p[3];
    ICETRAJ_ASSERT_OK(icetraj_batch_event(b, i, nullptr, p, nullptr, nullptr));
    EXPECT_NEAR(p[0], 2.0, 1e-9);
  }
  icetraj_batch_free(b);
  icetraj_field_free(f);
}

TEST(CapiBatch, StatesRoundTripAndNeedAStart) {
  icetraj_batch* b = nullptr;
  ICETRAJ_ASSERT_OK(icetraj_batch_new(ICETRAJ_MODEL_3DOF, ICETRAJ_AERO_SPHERE_DRAG, 3, &b));
  std::int32_t status[3];
  EXPECT_EQ(icetraj_batch_status(b, 3, status), ICETRAJ_ERROR_STATE);
  const double zero[3] = {0, 0, 0};
  icetraj_field* f = nullptr;
  ICETRAJ_ASSERT_OK(icetraj_field_uniform(zero, &f));
  EXPECT_EQ(icetraj_batch_advance(b, f, 1.0), ICETRAJ_ERROR_STATE);
  EXPECT_NE(std::string(icetraj_last_error()).find("icetraj_batch_advance: "), std::string::npos);
  const double d[3] = {0.25, -1, 3};
  ICETRAJ_ASSERT_OK(icetraj_batch_set_state(b, "delta_rate", 3, d));
  double back[3];
  ICETRAJ_ASSERT_OK(icetraj_batch_get_state(b, "delta_rate", 3, back));
  EXPECT_EQ(back[2], 3.0);
  ICETRAJ_ASSERT_OK(icetraj_batch_start(b));
  ICETRAJ_ASSERT_OK(icetraj_batch_status(b, 3, status));
  EXPECT_EQ(status[0], ICETRAJ_LANE_ACTIVE);
  icetraj_batch_free(b);
  icetraj_field_free(f);
}

}  // namespace
}  // namespace icetraj::capi_test
