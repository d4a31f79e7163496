#pragma once
// What the C API's tests share: a status check that prints the message, and a box of hexahedra
// given through the C API as a host's own arrays would be (tests/capi).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "icetraj.h"

namespace icetraj::capi_test {

/// ICETRAJ_OK, or the failure with icetraj_last_error()'s message.
#define ICETRAJ_EXPECT_OK(call)                                                  \
  do {                                                                           \
    const icetraj_status s_ = (call);                                            \
    EXPECT_EQ(s_, ICETRAJ_OK) << #call << ": " << icetraj_last_error();          \
  } while (0)
#define ICETRAJ_ASSERT_OK(call)                                                  \
  do {                                                                           \
    const icetraj_status s_ = (call);                                            \
    ASSERT_EQ(s_, ICETRAJ_OK) << #call << ": " << icetraj_last_error();          \
  } while (0)

/// n^3 hexahedra over [0, L]^3 as a host numbers them: node (i, j, k) = i + (n+1) (j + (n+1) k),
/// cell (i, j, k) = i + n (j + n k); the face z = 0 is the boundary "floor", the others "farfield".
struct HexBox {
  int n = 4;
  double L = 1.0;
  std::vector<double> xyz;
  std::vector<std::int32_t> types;
  std::vector<std::int64_t> offsets{0}, conn;
  std::vector<std::int32_t> floor_types, far_types;
  std::vector<std::int64_t> floor_offsets{0}, floor_conn, far_offsets{0}, far_conn;

  HexBox(int cells_per_side, double side) : n(cells_per_side), L(side) {
    const int m = n + 1;
    auto node = [&](int i, int j, int k) { return std::int64_t(i + m * (j + m * k)); };
    for (int k = 0; k < m; ++k)
      for (int j = 0; j < m; ++j)
        for (int i = 0; i < m; ++i) xyz.insert(xyz.end(), {L * i / n, L * j / n, L * k / n});
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          types.push_back(12);
          for (auto v : {node(i, j, k), node(i + 1, j, k), node(i + 1, j + 1, k), node(i, j + 1, k), node(i, j, k + 1),
                         node(i + 1, j, k + 1), node(i + 1, j + 1, k + 1), node(i, j + 1, k + 1)})
            conn.push_back(v);
          offsets.push_back(std::int64_t(conn.size()));
        }
    auto face = [&](bool floor, std::initializer_list<std::int64_t> q) {
      (floor ? floor_types : far_types).push_back(9);
      auto& c = floor ? floor_conn : far_conn;
      c.insert(c.end(), q);
      (floor ? floor_offsets : far_offsets).push_back(std::int64_t(c.size()));
    };
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) {
        face(true, {node(a, b, 0), node(a + 1, b, 0), node(a + 1, b + 1, 0), node(a, b + 1, 0)});
        face(false, {node(a, b, n), node(a + 1, b, n), node(a + 1, b + 1, n), node(a, b + 1, n)});
        face(false, {node(0, a, b), node(0, a + 1, b), node(0, a + 1, b + 1), node(0, a, b + 1)});
        face(false, {node(n, a, b), node(n, a + 1, b), node(n, a + 1, b + 1), node(n, a, b + 1)});
        face(false, {node(a, 0, b), node(a + 1, 0, b), node(a + 1, 0, b + 1), node(a, 0, b + 1)});
        face(false, {node(a, n, b), node(a + 1, n, b), node(a + 1, n, b + 1), node(a, n, b + 1)});
      }
  }
  std::int64_t nodes() const { return std::int64_t(xyz.size() / 3); }
  std::int64_t cells() const { return std::int64_t(types.size()); }
  /// u = a + G x at every node.
  std::vector<double> linearVelocity(const double a[3], const double G[3][3]) const {
    std::vector<double> u(xyz.size());
    for (std::size_t p = 0; p < xyz.size() / 3; ++p)
      for (int c = 0; c < 3; ++c)
        u[3 * p + c] = a[c] + G[c][0] * xyz[3 * p] + G[c][1] * xyz[3 * p + 1] + G[c][2] * xyz[3 * p + 2];
    return u;
  }
};

/// A field built from the box with velocity u (floor a wall when floor_is_wall), or null with a
/// test failure.
inline icetraj_field* buildBox(const HexBox& box, const std::vector<double>& u, bool floor_is_wall = true,
                               int outside = ICETRAJ_OUTSIDE_STOP, const double* freestream = nullptr) {
  icetraj_field_builder* b = nullptr;
  icetraj_field* f = nullptr;
  EXPECT_EQ(icetraj_field_builder_new(3, &b), ICETRAJ_OK) << icetraj_last_error();
  EXPECT_EQ(icetraj_field_builder_nodes(b, box.nodes(), box.xyz.data()), ICETRAJ_OK) << icetraj_last_error();
  EXPECT_EQ(icetraj_field_builder_cells(b, box.cells(), box.types.data(), box.offsets.data(), box.conn.data()),
            ICETRAJ_OK)
      << icetraj_last_error();
  EXPECT_EQ(icetraj_field_builder_boundary(b, "floor", floor_is_wall, std::int64_t(box.floor_types.size()),
                                           box.floor_types.data(), box.floor_offsets.data(), box.floor_conn.data()),
            ICETRAJ_OK)
      << icetraj_last_error();
  EXPECT_EQ(icetraj_field_builder_boundary(b, "farfield", 0, std::int64_t(box.far_types.size()), box.far_types.data(),
                                           box.far_offsets.data(), box.far_conn.data()),
            ICETRAJ_OK)
      << icetraj_last_error();
  EXPECT_EQ(icetraj_field_builder_velocity(b, box.nodes(), u.data()), ICETRAJ_OK) << icetraj_last_error();
  EXPECT_EQ(icetraj_field_builder_outside(b, outside, freestream), ICETRAJ_OK) << icetraj_last_error();
  EXPECT_EQ(icetraj_field_build(b, &f), ICETRAJ_OK) << icetraj_last_error();
  icetraj_field_builder_free(b);
  return f;
}

}  // namespace icetraj::capi_test
