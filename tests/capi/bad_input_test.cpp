// Bad input through the C API gets a status and a message naming the call, the argument and the
// index, never a crash (issue 17's bar): NULL pointers, wrong lengths, non-finite values, unknown
// cell types, connectivity out of range, inverted cells, a batch of another model. Each error is
// the calling thread's own.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "capi_test_util.hpp"

namespace icetraj::capi_test {
namespace {

/// `status` is `want` and icetraj_last_error() holds every one of `parts`.
void expectError(icetraj_status status, icetraj_status want, std::initializer_list<const char*> parts) {
  EXPECT_EQ(status, want) << icetraj_last_error();
  const std::string m = icetraj_last_error();
  for (const char* p : parts) EXPECT_NE(m.find(p), std::string::npos) << "\"" << p << "\" not in: " << m;
}

/// A builder with the box's nodes given.
icetraj_field_builder* withNodes(const HexBox& box) {
  icetraj_field_builder* b = nullptr;
  EXPECT_EQ(icetraj_field_builder_new(3, &b), ICETRAJ_OK);
  EXPECT_EQ(icetraj_field_builder_nodes(b, box.nodes(), box.xyz.data()), ICETRAJ_OK);
  return b;
}

TEST(CapiBadInput, NullPointers) {
  icetraj_field* f = reinterpret_cast<icetraj_field*>(0x1);  // (set to NULL by a failing call)
  expectError(icetraj_field_uniform(nullptr, &f), ICETRAJ_ERROR_INPUT, {"icetraj_field_uniform: u is NULL"});
  EXPECT_EQ(f, nullptr);
  const double u[3] = {1, 2, 3};
  expectError(icetraj_field_uniform(u, nullptr), ICETRAJ_ERROR_INPUT, {"icetraj_field_uniform: out is NULL"});
  expectError(icetraj_field_sample(nullptr, 1, u, nullptr, nullptr), ICETRAJ_ERROR_INPUT,
              {"icetraj_field_sample: f is NULL"});
  ICETRAJ_ASSERT_OK(icetraj_field_uniform(u, &f));
  expectError(icetraj_field_sample(f, 1, u, nullptr, nullptr), ICETRAJ_ERROR_INPUT, {"icetraj_field_sample: uvw is NULL"});
  expectError(icetraj_field_sample(f, 2, nullptr, nullptr, nullptr), ICETRAJ_ERROR_INPUT, {"xyz is NULL"});
  expectError(icetraj_field_sample(f, -1, u, nullptr, nullptr), ICETRAJ_ERROR_INPUT, {"n = -1: must be >= 0"});
  icetraj_case* c = nullptr;
  expectError(icetraj_case_load(nullptr, &c), ICETRAJ_ERROR_INPUT, {"icetraj_case_load: path is NULL"});
  expectError(icetraj_case_set(nullptr, "a", "b"), ICETRAJ_ERROR_INPUT, {"icetraj_case_set: c is NULL"});
  expectError(icetraj_batch_start(nullptr), ICETRAJ_ERROR_INPUT, {"icetraj_batch_start: b is NULL"});
  expectError(icetraj_batch_advance(nullptr, f, 1), ICETRAJ_ERROR_INPUT, {"b is NULL"});
  icetraj_batch* b = nullptr;
  ICETRAJ_ASSERT_OK(icetraj_batch_new(ICETRAJ_MODEL_3DOF, ICETRAJ_AERO_NONE, 2, &b));
  ICETRAJ_ASSERT_OK(icetraj_batch_start(b));
  expectError(icetraj_batch_advance(b, nullptr, 1), ICETRAJ_ERROR_INPUT, {"icetraj_batch_advance: f is NULL"});
  expectError(icetraj_batch_set_param(b, nullptr, 2, u), ICETRAJ_ERROR_INPUT, {"name is NULL"});
  expectError(icetraj_batch_set_param(b, "mass", 2, nullptr), ICETRAJ_ERROR_INPUT, {"values is NULL"});
  expectError(icetraj_result_size(nullptr, nullptr, nullptr), ICETRAJ_ERROR_INPUT, {"r is NULL"});
  icetraj_case_free(nullptr);  // (NULL is accepted by every *_free)
  icetraj_result_free(nullptr);
  icetraj_field_free(nullptr);
  icetraj_field_builder_free(nullptr);
  icetraj_batch_free(nullptr);
  icetraj_batch_free(b);
  icetraj_field_free(f);
}

TEST(CapiBadInput, WrongLengthsAndNonFiniteValues) {
  const HexBox box(2, 1.0);
  icetraj_field* f = buildBox(box, std::vector<double>(3 * std::size_t(box.nodes()), 1.0));
  ASSERT_NE(f, nullptr);
  std::vector<double> u(3 * std::size_t(box.nodes()), 2.0);
  expectError(icetraj_field_set_velocity(f, box.nodes() - 1, u.data()), ICETRAJ_ERROR_INPUT,
              {"icetraj_field_set_velocity: u: 78 values for 27 nodes (expected 81)"});
  u[3 * 5 + 2] = NAN;
  expectError(icetraj_field_set_velocity(f, box.nodes(), u.data()), ICETRAJ_ERROR_INPUT,
              {"u[17] = nan (node 5): not finite"});
  const double p[3] = {0.5, INFINITY, 0.5};
  double uvw[3];
  expectError(icetraj_field_sample(f, 1, p, uvw, nullptr), ICETRAJ_ERROR_INPUT, {"xyz[1] = inf (point 0): not finite"});
  std::vector<double> rho(std::size_t(box.nodes()), 1.0);
  rho[4] = -1;
  expectError(icetraj_field_set_density(f, box.nodes(), rho.data()), ICETRAJ_ERROR_INPUT, {"rho[4] = -1"});
  icetraj_field_free(f);

  icetraj_field_builder* b = nullptr;
  ICETRAJ_ASSERT_OK(icetraj_field_builder_new(3, &b));
  std::vector<double> xyz = box.xyz;
  xyz[3 * 7] = NAN;
  expectError(icetraj_field_builder_nodes(b, box.nodes(), xyz.data()), ICETRAJ_ERROR_INPUT,
              {"icetraj_field_builder_nodes: xyz[21] = nan (node 7): not finite"});
  expectError(icetraj_field_builder_cells(b, box.cells(), box.types.data(), box.offsets.data(), box.conn.data()),
              ICETRAJ_ERROR_STATE, {"the nodes come first"});
  icetraj_field_builder_free(b);

  icetraj_batch* bt = nullptr;
  ICETRAJ_ASSERT_OK(icetraj_batch_new(ICETRAJ_MODEL_6DOF, ICETRAJ_AERO_SPHERE_DRAG, 4, &bt));
  const double mass[4] = {1, 2, 0, 4};
  expectError(icetraj_batch_set_param(bt, "mass", 3, mass), ICETRAJ_ERROR_INPUT, {"values: 3 values for 4 lanes"});
  expectError(icetraj_batch_set_param(bt, "mass", 4, mass), ICETRAJ_ERROR_INPUT,
              {"icetraj_batch_set_param: values[2] = 0 (lane 2): must be > 0"});
  expectError(icetraj_batch_set_param(bt, "masse", 4, mass), ICETRAJ_ERROR_INPUT, {"no such parameter", "mass"});
  const double g[3] = {0, NAN, 0};
  expectError(icetraj_batch_set_integration(bt, 1e-4, 1, g, 1.2), ICETRAJ_ERROR_INPUT, {"gravity[1] = nan"});
  expectError(icetraj_batch_set_integration(bt, -1e-4, 1, nullptr, 1.2), ICETRAJ_ERROR_INPUT, {"dt = -0.0001: must be > 0"});
  const double q[4] = {0, 0, 0, 0};
  ICETRAJ_ASSERT_OK(icetraj_batch_set_state(bt, "q1", 4, q));  // a quaternion of zero norm
  expectError(icetraj_batch_start(bt), ICETRAJ_ERROR_INPUT, {"icetraj_batch_start: lane 0: release quaternion has zero norm"});
  icetraj_batch_free(bt);
}

TEST(CapiBadInput, CellsNamedByIndex) {
  const HexBox box(3, 1.0);  // 64 nodes, 27 cells
  {
    icetraj_field_builder* b = withNodes(box);
    std::vector<std::int32_t> types = box.types;
    types[2] = 7;
    expectError(icetraj_field_builder_cells(b, box.cells(), types.data(), box.offsets.data(), box.conn.data()),
                ICETRAJ_ERROR_INPUT, {"icetraj_field_builder_cells: types[2] = 7: not a VTK type"});
    types[2] = 5;  // a triangle in a 3D mesh
    expectError(icetraj_field_builder_cells(b, box.cells(), types.data(), box.offsets.data(), box.conn.data()),
                ICETRAJ_ERROR_INPUT, {"types[2] = 5"});
    std::vector<std::int64_t> conn = box.conn;
    conn[68] = 900;  // cell 8, its slot 4
    expectError(icetraj_field_builder_cells(b, box.cells(), box.types.data(), box.offsets.data(), conn.data()),
                ICETRAJ_ERROR_INPUT, {"icetraj_field_builder_cells: connectivity[68] = 900 (cell 8): node out of range (0..63)"});
    std::vector<std::int64_t> offsets = box.offsets;
    offsets[5] = 39;
    expectError(icetraj_field_builder_cells(b, box.cells(), box.types.data(), offsets.data(), box.conn.data()),
                ICETRAJ_ERROR_INPUT, {"offsets[5] = 39 (cell 4): a hexahedron takes 8 nodes"});
    offsets = box.offsets;
    offsets.back() = -5;
    expectError(icetraj_field_builder_cells(b, box.cells(), box.types.data(), offsets.data(), box.conn.data()),
                ICETRAJ_ERROR_INPUT, {"offsets[27] = -5: must be >= 0"});
    std::vector<std::int64_t> faces = box.floor_conn;
    faces[5] = 64;
    expectError(icetraj_field_builder_boundary(b, "floor", 1, std::int64_t(box.floor_types.size()),
                                               box.floor_types.data(), box.floor_offsets.data(), faces.data()),
                ICETRAJ_ERROR_INPUT, {"boundary \"floor\": connectivity[5] = 64 (face 1): node out of range"});
    icetraj_field_builder_free(b);
  }
  {
    // an inverted cell (two nodes of one hexahedron swapped, the others as they are)
    icetraj_field_builder* b = withNodes(box);
    std::vector<std::int64_t> conn = box.conn;
    std::swap(conn[8 * 17 + 0], conn[8 * 17 + 4]);
    ICETRAJ_ASSERT_OK(icetraj_field_builder_cells(b, box.cells(), box.types.data(), box.offsets.data(), conn.data()));
    const std::vector<double> u(3 * std::size_t(box.nodes()), 1.0);
    ICETRAJ_ASSERT_OK(icetraj_field_builder_velocity(b, box.nodes(), u.data()));
    icetraj_field* f = nullptr;
    expectError(icetraj_field_build(b, &f), ICETRAJ_ERROR_INPUT, {"icetraj_field_build: mesh: cell 17 (hexahedron)"});
    EXPECT_EQ(f, nullptr);
    icetraj_field_builder_free(b);
  }
  {
    icetraj_field_builder* b = withNodes(box);
    ICETRAJ_ASSERT_OK(icetraj_field_builder_cells(b, box.cells(), box.types.data(), box.offsets.data(), box.conn.data()));
    icetraj_field* f = nullptr;
    expectError(icetraj_field_build(b, &f), ICETRAJ_ERROR_STATE, {"no velocity"});
    expectError(icetraj_field_builder_outside(b, 7, nullptr), ICETRAJ_ERROR_INPUT, {"policy = 7"});
    expectError(icetraj_field_builder_outside(b, ICETRAJ_OUTSIDE_FREESTREAM, nullptr), ICETRAJ_ERROR_INPUT,
                {"freestream is NULL"});
    icetraj_field_builder_free(b);
  }
  icetraj_field_builder* b = nullptr;
  expectError(icetraj_field_builder_new(1, &b), ICETRAJ_ERROR_INPUT, {"dimension = 1: must be 2 or 3"});
}

TEST(CapiBadInput, ABatchOfAnotherModel) {
  icetraj_batch* b = nullptr;
  expectError(icetraj_batch_new(ICETRAJ_MODEL_6DOF, ICETRAJ_AERO_FLAT_PLATE_EMPIRICAL, 4, &b), ICETRAJ_ERROR_INPUT,
              {"aero = flat_plate_empirical: not a model of a 6dof batch"});
  expectError(icetraj_batch_new(static_cast<icetraj_model>(5), ICETRAJ_AERO_NONE, 4, &b), ICETRAJ_ERROR_INPUT,
              {"model = 5"});
  expectError(icetraj_batch_new(ICETRAJ_MODEL_3DOF, ICETRAJ_AERO_NONE, 0, &b), ICETRAJ_ERROR_INPUT, {"n = 0"});
  ICETRAJ_ASSERT_OK(icetraj_batch_new(ICETRAJ_MODEL_3DOF, ICETRAJ_AERO_NONE, 4, &b));
  const double q[4] = {1, 0, 0, 0};
  expectError(icetraj_batch_set_state(b, "q1", 4, q), ICETRAJ_ERROR_STATE,
              {"icetraj_batch_set_state: name = \"q1\": a state of 6-DOF batches, not of this 3dof batch"});
  expectError(icetraj_batch_set_state(b, "theta", 4, q), ICETRAJ_ERROR_INPUT, {"no such state", "delta"});
  ICETRAJ_ASSERT_OK(icetraj_batch_start(b));
  expectError(icetraj_batch_event(b, 4, nullptr, nullptr, nullptr, nullptr), ICETRAJ_ERROR_INPUT,
              {"lane 4 out of range (0..3)"});
  icetraj_batch_free(b);
}

TEST(CapiBadInput, EachThreadHasItsOwnError) {
  ICETRAJ_ASSERT_OK(icetraj_set_threads(0));
  EXPECT_STREQ(icetraj_last_error(), "");
  expectError(icetraj_set_threads(-2), ICETRAJ_ERROR_INPUT, {"icetraj_set_threads: threads = -2: must be >= 0"});
  std::string other = "unset";
  std::thread t([&] { other = icetraj_last_error(); });
  t.join();
  EXPECT_EQ(other, "");
  EXPECT_NE(std::string(icetraj_last_error()), "");
  EXPECT_STREQ(icetraj_version(), ICETRAJ_VERSION);
}

}  // namespace
}  // namespace icetraj::capi_test
