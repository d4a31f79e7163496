// libFuzzer target: a flowfield from a host's arrays through the C API (icetraj_field_builder_*,
// icetraj_field_build), then sampled, given a new velocity and flown through by a few fragments
// (tests/fuzz/corpus/field_arrays/ holds the seeds, made by make_field_arrays_seeds.py). Every call
// must return a status, never crash; ICETRAJ_ERROR_INTERNAL or ICETRAJ_ERROR_MEMORY (the sizes
// here are small) is a finding.
//
// The input, read front to back (missing bytes read as 0):
//   u8 flags: bit 0 a 3D mesh (else 2D), bit 1 outside freestream, bit 2 a density, bit 3 node
//             coordinates and velocities as raw doubles (else int8 / 4), bit 4 offsets from 1
//   u8 nodes (at most 64), then 3 coordinates per node
//   u8 cells (at most 64), then per cell: u8 VTK type, u8 node count k (the offsets are the running
//      sum of the k), k x i8 node index
//   u8 boundary sets (at most 3), then per set: u8 is_wall, u8 faces (at most 32), per face as a cell
//   3 velocity components per node, then a density per node (bit 2)
//   the rest: points to sample (and to start fragments at), 3 coordinates each
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "icetraj.h"

namespace {

struct Reader {
  const std::uint8_t* p;
  std::size_t n, at = 0;
  std::uint8_t u8() { return at < n ? p[at++] : 0; }
  double number(bool raw) {
    if (!raw) return static_cast<std::int8_t>(u8()) / 4.0;
    double v = 0;
    std::uint8_t b[8] = {};
    for (std::uint8_t& x : b) x = u8();
    std::memcpy(&v, b, sizeof v);
    return v;
  }
  bool done() const { return at >= n; }
};

/// A status the API may give for bad input; anything else stops the fuzzer with the message.
void check(icetraj_status s, const char* call) {
  if (s == ICETRAJ_ERROR_INTERNAL || s == ICETRAJ_ERROR_MEMORY) {
    std::fprintf(stderr, "fuzz_field_arrays: %s: status %d: %s\n", call, int(s), icetraj_last_error());
    std::abort();
  }
}

/// Cells or faces: types, offsets (running sums of the node counts, + shift) and node indices.
struct Cells {
  std::vector<std::int32_t> types;
  std::vector<std::int64_t> offsets, conn;
  void read(Reader& r, int count, std::int64_t shift) {
    offsets.assign(1, shift);
    for (int c = 0; c < count; ++c) {
      types.push_back(r.u8());
      const int k = r.u8() % 9;
      for (int j = 0; j < k; ++j) conn.push_back(static_cast<std::int8_t>(r.u8()));
      offsets.push_back(offsets.back() + k);
    }
  }
  std::int64_t size() const { return std::int64_t(types.size()); }
};

void flyThrough(icetraj_field* f, const std::vector<double>& points) {
  const std::int64_t n = std::min<std::int64_t>(4, std::int64_t(points.size() / 3));
  if (n == 0) return;
  icetraj_batch* b = nullptr;
  check(icetraj_batch_new(ICETRAJ_MODEL_6DOF, ICETRAJ_AERO_SPHERE_DRAG, n, &b), "icetraj_batch_new");
  if (!b) return;
  const double g[3] = {0, 0, -9.8};
  check(icetraj_batch_set_integration(b, 1e-3, 0.05, g, 1.2), "icetraj_batch_set_integration");
  const char* names[3] = {"x", "y", "z"};
  std::vector<double> column(static_cast<std::size_t>(n));
  for (int a = 0; a < 3; ++a) {
    for (std::int64_t i = 0; i < n; ++i) column[std::size_t(i)] = points[3 * std::size_t(i) + std::size_t(a)];
    check(icetraj_batch_set_state(b, names[a], n, column.data()), "icetraj_batch_set_state");
  }
  check(icetraj_batch_start(b), "icetraj_batch_start");
  for (int k = 1; k <= 4; ++k) check(icetraj_batch_advance(b, f, 0.01 * k), "icetraj_batch_advance");
  std::vector<std::int32_t> status(static_cast<std::size_t>(n));
  check(icetraj_batch_status(b, n, status.data()), "icetraj_batch_status");
  for (std::int64_t i = 0; i < n; ++i) {
    const char* wall = nullptr;
    double t, x[3], u[3];
    check(icetraj_batch_event(b, i, &t, x, u, &wall), "icetraj_batch_event");
  }
  icetraj_batch_free(b);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader r{data, size};
  const std::uint8_t flags = r.u8();
  const bool raw = flags & 8;
  const int dim = flags & 1 ? 3 : 2;
  const int nodes = r.u8() % 65;
  std::vector<double> xyz;
  for (int i = 0; i < 3 * nodes; ++i) xyz.push_back(r.number(raw));
  Cells cells;
  cells.read(r, r.u8() % 65, flags & 16 ? 1 : 0);
  std::vector<std::pair<int, Cells>> sets(r.u8() % 4);
  for (auto& [wall, faces] : sets) {
    wall = r.u8() & 1;
    faces.read(r, r.u8() % 33, 0);
  }
  std::vector<double> u, rho;
  for (int i = 0; i < 3 * nodes; ++i) u.push_back(r.number(raw));
  if (flags & 4)
    for (int i = 0; i < nodes; ++i) rho.push_back(r.number(raw));
  std::vector<double> points;
  while (!r.done() && points.size() < 3 * 64) points.push_back(r.number(raw));
  points.resize(points.size() / 3 * 3);

  icetraj_field_builder* b = nullptr;
  check(icetraj_field_builder_new(dim, &b), "icetraj_field_builder_new");
  check(icetraj_field_builder_nodes(b, nodes, xyz.data()), "icetraj_field_builder_nodes");
  check(icetraj_field_builder_cells(b, cells.size(), cells.types.data(), cells.offsets.data(), cells.conn.data()),
        "icetraj_field_builder_cells");
  static const char* kNames[3] = {"wall", "farfield", "inlet"};
  for (std::size_t s = 0; s < sets.size(); ++s)
    check(icetraj_field_builder_boundary(b, kNames[s], sets[s].first, sets[s].second.size(), sets[s].second.types.data(),
                                         sets[s].second.offsets.data(), sets[s].second.conn.data()),
          "icetraj_field_builder_boundary");
  check(icetraj_field_builder_velocity(b, nodes, u.data()), "icetraj_field_builder_velocity");
  if (!rho.empty()) check(icetraj_field_builder_density(b, nodes, rho.data()), "icetraj_field_builder_density");
  const double freestream[3] = {30, 0, 0};
  check(icetraj_field_builder_outside(b, flags & 2 ? ICETRAJ_OUTSIDE_FREESTREAM : ICETRAJ_OUTSIDE_STOP, freestream),
        "icetraj_field_builder_outside");
  icetraj_field* f = nullptr;
  check(icetraj_field_build(b, &f), "icetraj_field_build");
  icetraj_field_builder_free(b);
  if (!f) return 0;
  const std::int64_t np = std::int64_t(points.size() / 3);
  std::vector<double> uvw(points.size());
  std::vector<std::int64_t> cell(static_cast<std::size_t>(np));
  check(icetraj_field_sample(f, np, points.data(), uvw.data(), cell.data()), "icetraj_field_sample");
  for (double& v : u) v *= -0.5;
  check(icetraj_field_set_velocity(f, nodes, u.data()), "icetraj_field_set_velocity");
  flyThrough(f, points);
  icetraj_field_free(f);
  return 0;
}
