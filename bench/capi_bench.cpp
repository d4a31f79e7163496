// The C API's boundary cost (issue 17's bar): 4096 fragments advanced by one host step through
// icetraj_batch_advance against the C++ batch doing the same work (kernel::Integrator::step on a
// ParticleBatch, as a C++ host or the campaign driver steps it), both in one binary. 6-DOF plates,
// in uniform air and in a mesh flowfield built from the same arrays (a 24^3 mixed block mesh, the
// C API's field from its arrays, the C++ one from buildMesh), host steps of 1 and 10 RK4 steps of
// 1e-4 s; BM_CapiUniform/0 is a call with no step due (what a call costs by itself). Every 50 host steps the fragments are put back where they started (timing paused), so
// that the lanes stay in the mesh and warm, as a host's do between its steps.
//   capi_bench --benchmark_repetitions=5 --benchmark_filter=Mesh
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "icetraj.h"
#include "kernel/batch.hpp"
#include "kernel/integrator.hpp"
#include "kernel/mass_properties.hpp"
#include "kernel/rotation.hpp"
#include "mesh/block_mesh.hpp"
#include "mesh/mesh_flow.hpp"

namespace ik = icetraj::kernel;
namespace im = icetraj::mesh;

namespace {

constexpr std::int64_t kLanes = 4096;
constexpr double kDt = 1e-4;
constexpr int kReset = 50;  // host steps between resets

void ok(icetraj_status s) {
  if (s != ICETRAJ_OK) {
    std::fprintf(stderr, "capi_bench: %s\n", icetraj_last_error());
    std::abort();
  }
}

/// The fragments' start: positions in the upstream part of the unit box, orientations spread.
struct Start {
  std::vector<double> x, y, z, q1, q2, q3, q4;
  Start() {
    for (std::int64_t i = 0; i < kLanes; ++i) {
      const double a = double(i) / kLanes;
      x.push_back(0.1 + 0.2 * std::fmod(a * 37.0, 1.0));
      y.push_back(0.1 + 0.8 * std::fmod(a * 61.0, 1.0));
      z.push_back(0.3 + 0.6 * std::fmod(a * 83.0, 1.0));
      const ik::Quat q = ik::quatFromEuler(3.0 * a, 0.2, -1.4 + a);
      q1.push_back(q[0]), q2.push_back(q[1]), q3.push_back(q[2]), q4.push_back(q[3]);
    }
  }
};
const Start& start() {
  static const Start s;
  return s;
}

/// The air: a linear field on a mixed block mesh (u about 3 m/s along x), or the same uniform.
const im::RawMesh& blockRaw() {
  static const im::RawMesh raw = [] {
    im::BlockSpec s;
    s.nx = s.ny = s.nz = 24;
    s.jitter = 0.1;
    im::RawMesh r = im::blockMesh(s);
    const double a[3] = {3.0, 0.5, -0.2};
    const double G[3][3] = {{0.5, -0.2, 0.1}, {0.3, 0.1, -0.4}, {-0.1, 0.2, 0.05}};
    im::addLinearField(r, "U", 3, a, G, false);
    return r;
  }();
  return raw;
}

// ---- C++: a ParticleBatch and an Integrator -------------------------------------------------------

ik::FragmentParams plateParams() {
  const ik::MassProperties mp = ik::squarePlate(0.01, 0.001, 917);
  ik::FragmentParams p;
  p.mass = mp.mass, p.inertia = mp.inertia, p.area = mp.reference_area, p.chord = mp.reference_length;
  return p;
}

void armCxx(ik::ParticleBatch& b) {
  const Start& s = start();
  const ik::FragmentParams p = plateParams();
  for (std::int64_t i = 0; i < kLanes; ++i) {
    ik::FragmentState f;
    const std::size_t k = std::size_t(i);
    f.position = {s.x[k], s.y[k], s.z[k]};
    f.q = {s.q1[k], s.q2[k], s.q3[k], s.q4[k]};
    b.set(k, f, p);
  }
}

void runCxx(benchmark::State& st, const ik::FlowField& flow) {
  const int steps = int(st.range(0));
  ik::IntegratorConfig cfg;
  cfg.model = ik::Model::Dof6;
  cfg.aero = ik::AeroModel::FlatPlate6Dof;
  cfg.dt = kDt;
  cfg.t_max = 100;
  const ik::Integrator integ(cfg, flow);
  ik::ParticleBatch b(ik::Model::Dof6, kLanes);
  armCxx(b);
  int n = 0;
  for (auto _ : st) {
    for (int k = 0; k < steps && b.activeCount() > 0; ++k) integ.step(b);  // (Integrator::run's loop)
    if (++n % kReset == 0) {
      st.PauseTiming();
      armCxx(b);
      st.ResumeTiming();
    }
  }
  st.counters["ns_per_lane_step"] = benchmark::Counter(double(st.iterations()) * double(kLanes) * steps,
                                                       benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_CxxUniform(benchmark::State& st) {
  const ik::UniformFlow air({3.0, 0.5, -0.2});
  runCxx(st, air);
}

void BM_CxxMesh(benchmark::State& st) {
  im::MeshOptions o;
  o.walls = {"wall"};
  o.warn_fast_nodes = false;
  const im::MeshFlowField air(im::buildMesh(blockRaw(), o));
  runCxx(st, air);
}

// ---- C: icetraj_batch_advance ----------------------------------------------------------------------

void armC(icetraj_batch* b) {
  const Start& s = start();
  const char* names[7] = {"x", "y", "z", "q1", "q2", "q3", "q4"};
  const std::vector<double>* cols[7] = {&s.x, &s.y, &s.z, &s.q1, &s.q2, &s.q3, &s.q4};
  const std::vector<double> zero(kLanes, 0.0);
  for (int c = 0; c < 7; ++c) ok(icetraj_batch_set_state(b, names[c], kLanes, cols[c]->data()));
  for (const char* v : {"t", "u", "v", "w", "p", "q", "r"}) ok(icetraj_batch_set_state(b, v, kLanes, zero.data()));
  ok(icetraj_batch_start(b));
}

void runC(benchmark::State& st, const icetraj_field* f) {
  const int steps = int(st.range(0));
  icetraj_batch* b = nullptr;
  ok(icetraj_batch_new(ICETRAJ_MODEL_6DOF, ICETRAJ_AERO_FLAT_PLATE_6DOF, kLanes, &b));
  const double g[3] = {0, -9.80665, 0};
  ok(icetraj_batch_set_integration(b, kDt, 100, g, 1.225));
  ok(icetraj_batch_set_plate(b, ICETRAJ_SHAPE_SQUARE_PLATE, 0.01, 0, 0.001, 917));
  armC(b);
  int n = 0;
  double t = 0;
  for (auto _ : st) {
    t += steps * kDt;  // the host's time after its step
    ok(icetraj_batch_advance(b, f, t));
    if (++n % kReset == 0) {
      st.PauseTiming();
      armC(b);
      t = 0;
      st.ResumeTiming();
    }
  }
  st.counters["ns_per_lane_step"] = benchmark::Counter(double(st.iterations()) * double(kLanes) * steps,
                                                       benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  icetraj_batch_free(b);
}

void BM_CapiUniform(benchmark::State& st) {
  const double u[3] = {3.0, 0.5, -0.2};
  icetraj_field* f = nullptr;
  ok(icetraj_field_uniform(u, &f));
  runC(st, f);
  icetraj_field_free(f);
}

void BM_CapiMesh(benchmark::State& st) {
  const im::RawMesh& raw = blockRaw();
  std::vector<std::int32_t> types;
  for (const im::CellType t : raw.types) types.push_back(std::int32_t(t));
  icetraj_field_builder* b = nullptr;
  ok(icetraj_field_builder_new(3, &b));
  const std::int64_t nodes = std::int64_t(raw.points.size() / 3);
  ok(icetraj_field_builder_nodes(b, nodes, raw.points.data()));
  ok(icetraj_field_builder_cells(b, std::int64_t(types.size()), types.data(), raw.offsets.data(),
                                 raw.connectivity.data()));
  for (const im::BoundarySet& s : raw.boundaries) {
    std::vector<std::int32_t> ft;
    for (const im::CellType t : s.types) ft.push_back(std::int32_t(t));
    ok(icetraj_field_builder_boundary(b, s.name.c_str(), s.name == "wall", std::int64_t(ft.size()), ft.data(),
                                      s.offsets.data(), s.connectivity.data()));
  }
  ok(icetraj_field_builder_velocity(b, nodes, raw.point_data.at("U").values.data()));
  icetraj_field* f = nullptr;
  ok(icetraj_field_build(b, &f));
  icetraj_field_builder_free(b);
  runC(st, f);
  icetraj_field_free(f);
}

}  // namespace

// (pairs side by side: the C++ batch, then the C API on the same work)
BENCHMARK(BM_CxxUniform)->Arg(1)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CapiUniform)->Arg(0)->Arg(1)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CxxMesh)->Arg(1)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CapiMesh)->Arg(1)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
