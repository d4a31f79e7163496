// Point location and interpolation on a generated mixed mesh (issue 3, "Benchmarks"): ns per
// locate-and-interpolate query for
//   (a) the neighbour walk, particles moving along straight lines (step = Arg/100 of a cell),
//   (b) cold BVH queries, rtcPointQuery (Arg 0) and the zero-length rtcOccluded1 ray (Arg 1), and
//       the traversal alone, without the cell tests (and, for scale, the machine's latency of one
//       dependent load in buffers of 1 to 256 MiB),
//   (c) brute force over all cells (the thesis' search; a few points per iteration),
// the 6-DOF kernel's ns per particle-step in the mesh flowfield versus a uniform one (and the
// 3-DOF kernel's in a 2D mesh), the misses
// against the brute-force reference (adversarial points, boundary-layer cells of aspect ratio
// 1000, just outside), and the memory per cell of the mesh and the BVH.
//
// The mesh and points: bench/block_mesh_fixture.hpp (n^3 jittered hexahedra cut into hexahedra,
// pyramids, wedges and tetrahedra: 1,029,600 cells at n = 60), shared with vtk_locator_bench.
// One thread. Run: build-mesh/bench/mesh_bench --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <random>
#include <vector>

#include "bench/block_mesh_fixture.hpp"
#include "kernel/integrator.hpp"
#include "mesh/cell_locator.hpp"
#include "mesh/mesh_flow.hpp"

namespace ik = icetraj::kernel;
namespace im = icetraj::mesh;

namespace {

using icetraj::bench::interpolate;
using icetraj::bench::perQuery;
using icetraj::bench::queryEachPoint;
using Fixture = icetraj::bench::BlockMeshFixture;

Fixture& fixture() {
  static Fixture f = icetraj::bench::makeBlockMeshFixture();
  return f;
}

void meshCounters(benchmark::State& st) { icetraj::bench::memoryCounters(st, fixture()); }

// (a) The walk: particles on straight lines through the cube (reflected at its faces), sampled
// in tiles of 128 lanes through MeshFlowField::sample with their cell hints, Newton starts
// (FlowQuery::xi) and lane cache (FlowQuery::cache), as the integrator does once per RK4 stage.
// Args: step in % of the cell size; 0 = 4096 particles scattered over the whole mesh in random
// directions (the worst case for the caches), 1 = a stream of 1024 released in a 0.05-wide cube
// flying roughly along +x (fragments shed from one place); cache 1 = with the lane cache (what
// the integrator does), 0 = without (every query reads the mesh: what a caller without one gets).
void BM_WalkTrajectories(benchmark::State& st) {
  const Fixture& f = fixture();
  const double h = 1.0 / f.n, step = h * double(st.range(0)) / 100.0;
  const bool stream = st.range(1) == 1;
  const std::size_t n_lanes = stream ? 1024 : 4096;
  constexpr std::size_t kTile = 128;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> G(0.0, 1.0);
  std::vector<double> x(n_lanes), y(n_lanes), z(n_lanes), dx(n_lanes), dy(n_lanes), dz(n_lanes), u(n_lanes), v(n_lanes),
      w(n_lanes), rho(n_lanes);
  std::vector<std::uint8_t> act(n_lanes, 1), flag(n_lanes);
  std::vector<std::int32_t> cell(n_lanes, -1);
  std::vector<double> xi(3 * n_lanes, std::nan(""));  // Newton's starts, as the integrator keeps them
  // The field's per-lane cache, as the integrator keeps it (FlowQuery::cache); Arg 2 = 0 runs
  // without it (every query reads the mesh).
  const bool cached = st.range(2) != 0;
  std::vector<double> cache(f.flow->laneCacheColumns() * n_lanes, 0.0);
  for (std::size_t i = 0; i < n_lanes; ++i) {
    x[i] = f.points[i][0], y[i] = f.points[i][1], z[i] = f.points[i][2];
    double a = G(rng), b = G(rng), c = G(rng);
    if (stream) {
      x[i] = 0.1 + 0.05 * x[i], y[i] = 0.475 + 0.05 * y[i], z[i] = 0.475 + 0.05 * z[i];
      a = 10 + std::fabs(a), b *= 0.5, c *= 0.5;
    }
    const double r = std::sqrt(a * a + b * b + c * c);
    dx[i] = step * a / r, dy[i] = step * b / r, dz[i] = step * c / r;
  }
  auto tile = [&](std::size_t i0) {
    ik::FlowQuery q;
    q.n = kTile;
    q.x = x.data() + i0, q.y = y.data() + i0, q.z = z.data() + i0;
    q.active = act.data() + i0;
    q.u = u.data() + i0, q.v = v.data() + i0, q.w = w.data() + i0, q.rho = rho.data() + i0;
    q.cell = cell.data() + i0;
    for (int a = 0; a < 3; ++a) q.xi[a] = xi.data() + a * n_lanes + i0;
    q.flag = flag.data() + i0;
    if (cached) q.cache = cache.data() + i0 * f.flow->laneCacheColumns();  // (i0: whole blocks)
    f.flow->sample(q);
  };
  for (std::size_t i0 = 0; i0 < n_lanes; i0 += kTile) tile(i0);  // first location (cold), untimed
  double queries = 0;
  std::int64_t bad = 0;
  for (auto _ : st) {
    for (std::size_t i = 0; i < n_lanes; ++i) {
      auto move = [](double& p, double& d) {
        p += d;
        if (p < 0) p = -p, d = -d;
        if (p > 1) p = 2 - p, d = -d;
      };
      move(x[i], dx[i]);
      move(y[i], dy[i]);
      move(z[i], dz[i]);
    }
    for (std::size_t i0 = 0; i0 < n_lanes; i0 += kTile) tile(i0);
    for (std::size_t i = 0; i < n_lanes; ++i) bad += flag[i] != ik::kFlowOk;
    queries += n_lanes;
    benchmark::DoNotOptimize(u.data());
  }
  perQuery(st, queries);
  st.counters["not_ok"] = double(bad);
  meshCounters(st);
}

// (b) Cold BVH queries at random points, then the interpolation.
void BM_ColdBvh(benchmark::State& st) { icetraj::bench::coldBvhQueries(st, fixture()); }

// (b') The same points located and interpolated all at once (MeshFlowField::sampleScattered: in
// their Morton order), on Arg threads: what a caller with many points and no hints (a probe, a
// field transfer) gets. Per point and wall time, so Arg 2 is throughput on two threads.
void BM_ColdBvhMany(benchmark::State& st) { icetraj::bench::coldBvhMany(st, fixture()); }

// The BVH traversal alone (rtcPointQuery with a callback that only counts the cells whose boxes
// hold the point) at the same points: the part of (b) that Embree's traversal costs, and the cells
// it leaves to test per query.
void BM_BvhTraversalOnly(benchmark::State& st) {
  const Fixture& f = fixture();
  const im::CellLocator& loc = f.flow->locator();
  double candidates = 0;
  queryEachPoint(st, f, [&](const im::Vec3& p) { candidates += loc.bvhCandidates(p); });
  st.counters["candidates_per_query"] = candidates / double(st.iterations());
}

// The machine's latency of one dependent load at a random line of a buffer of Arg MiB (a random
// cyclic permutation, chased): the unit a cold query pays per level of the BVH beyond the caches
// and per step of cell -> node slots -> node records. Not a measure of our code. (The buffer is
// allocated as the mesh's arrays are: on huge pages from 4 MiB, unless ICETRAJ_HUGEPAGES=0.)
void BM_MemoryLatency(benchmark::State& st) {
  const std::size_t lines = (std::size_t(st.range(0)) << 20) / 64;
  std::vector<std::size_t, im::CacheLineAllocator<std::size_t>> next(lines * 8);
  std::vector<std::size_t> order(lines);
  for (std::size_t i = 0; i < lines; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), std::mt19937_64(1));
  for (std::size_t i = 0; i < lines; ++i) next[order[i] * 8] = order[(i + 1) % lines] * 8;
  std::size_t at = 0;
  double loads = 0;
  for (auto _ : st) {
    for (int k = 0; k < 1000; ++k) at = next[at];
    loads += 1000;
  }
  benchmark::DoNotOptimize(at);
  st.counters["ns_per_load"] = benchmark::Counter(loads * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// (c) Brute force: every cell's box, then the exact test where the box holds the point.
void BM_BruteForce(benchmark::State& st) {
  const Fixture& f = fixture();
  const im::CellLocator& loc = f.flow->locator();
  double sum = 0;
  queryEachPoint(st, f, [&](const im::Vec3& p) { sum += interpolate(*f.mesh, loc.findBruteForce(p)); });
  benchmark::DoNotOptimize(sum);
  st.counters["cells"] = f.mesh->cellCount();
}

/// The kernel benchmarks' loop: arm every lane, then step the batch, re-arming the lanes that
/// finished; reports ns per particle-step.
template <class Arm>
void stepAndRearm(benchmark::State& st, const ik::Integrator& integ, ik::ParticleBatch& b, std::size_t lanes,
                  Arm&& arm) {
  for (std::size_t i = 0; i < lanes; ++i) arm(i);
  std::int64_t steps = 0;
  for (auto _ : st) {
    integ.step(b);
    steps += std::int64_t(lanes);
    for (std::size_t i = 0; i < lanes; ++i)
      if (b.status(i) != ik::Status::Active) arm(i);
  }
  st.SetItemsProcessed(steps);
  st.counters["ns_per_particle_step"] =
      benchmark::Counter(double(steps) * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The 6-DOF kernel (flat_plate_6dof) in the mesh flowfield versus the same field uniform:
// ns per particle-step (4 flowfield queries each), 1024 lanes, re-armed when they finish.
void BM_Kernel6Dof(benchmark::State& st) {
  const Fixture& f = fixture();
  const bool mesh = st.range(0) == 1;
  const double* field_a = icetraj::bench::kFieldA;
  const ik::UniformFlow uniform({field_a[0], field_a[1], field_a[2]});
  const ik::FlowField& flow = mesh ? static_cast<const ik::FlowField&>(*f.flow) : uniform;
  ik::IntegratorConfig cfg;
  cfg.model = ik::Model::Dof6;
  cfg.aero = ik::AeroModel::FlatPlate6Dof;
  cfg.dt = 1e-4;
  cfg.t_max = 10;
  cfg.gravity = {0, 0, -9.80665};
  const ik::Integrator integ(cfg, flow);
  constexpr std::size_t kLanes = 1024;
  ik::ParticleBatch b(ik::Model::Dof6, kLanes);
  ik::FragmentParams p;
  p.mass = 0.05;
  p.area = 0.01;
  p.chord = 0.1;
  p.inertia = {{{4e-5, 0, 0}, {0, 4e-5, 0}, {0, 0, 8e-5}}};
  p.damping = {1e-4, 1e-4, 1e-4};
  auto arm = [&](std::size_t i) {
    ik::FragmentState s;
    const im::Vec3& q = f.points[i];
    s.position = {0.1 + 0.3 * q[0], 0.1 + 0.8 * q[1], 0.5 + 0.45 * q[2]};
    const double a = 3.0 * q[0];
    s.q = {std::cos(a), std::sin(a) * 0.6, std::sin(a) * 0.8, 0};
    b.set(i, s, p);
  };
  stepAndRearm(st, integ, b, kLanes, arm);
}

// The 3-DOF kernel (flat_plate_empirical, the thesis' 2D cases) in a 2D mesh flowfield versus
// the same field uniform: ns per particle-step, 1024 lanes, re-armed when they finish. The mesh:
// 400 x 400 jittered quads on the unit square, about half cut into triangles (240k cells), with
// the block fixture's linear velocity (its x-y part).
void BM_Kernel3Dof2D(benchmark::State& st) {
  static const std::shared_ptr<const im::UnstructuredMesh> mesh = [] {
    im::RawMesh raw = im::planarMesh(400, 400, {0, 0, 0}, {1, 1, 0}, 0.15, 1);
    double g[3][3] = {};
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) g[i][j] = icetraj::bench::kFieldG[i][j];
    const double a[3] = {icetraj::bench::kFieldA[0], icetraj::bench::kFieldA[1], 0};
    im::addLinearField(raw, "U", 3, a, g, false);
    return std::make_shared<const im::UnstructuredMesh>(im::buildMesh(raw, im::MeshOptions{}));
  }();
  static const im::MeshFlowField field(mesh);
  const bool on_mesh = st.range(0) == 1;
  const ik::UniformFlow uniform({icetraj::bench::kFieldA[0], icetraj::bench::kFieldA[1], 0});
  const ik::FlowField& flow = on_mesh ? static_cast<const ik::FlowField&>(field) : uniform;
  ik::IntegratorConfig cfg;
  cfg.model = ik::Model::Dof3;
  cfg.aero = ik::AeroModel::FlatPlateEmpirical;
  cfg.dt = 1e-4;
  cfg.t_max = 10;
  cfg.gravity = {0, -9.80665, 0};
  const ik::Integrator integ(cfg, flow);
  constexpr std::size_t kLanes = 1024;
  ik::ParticleBatch b(ik::Model::Dof3, kLanes);
  ik::FragmentParams p;
  p.mass = 0.05;
  p.area = 0.01;
  p.chord = 0.05;
  p.inertia = {{{4e-5, 0, 0}, {0, 4e-5, 0}, {0, 0, 8e-5}}};  // (3-DOF: inertia[1][1])
  p.damping = {1e-4, 1e-4, 1e-4};
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto arm = [&](std::size_t i) {
    ik::FragmentState s;
    s.position = {0.1 + 0.3 * U(rng), 0.2 + 0.6 * U(rng), 0};
    s.delta = 3.0 * U(rng);  // the plate's angle about z
    b.set(i, s, p);
  };
  stepAndRearm(st, integ, b, kLanes, arm);
  if (on_mesh) st.counters["cells"] = double(mesh->cellCount());
}

// Misses against the brute-force reference: find() (walk from a neighbouring cell, BVH fallback)
// and both BVH traversals, on a boundary-layer mesh (first layer 1/1000 of the cell width) at
// vertices, edge midpoints, face centroids, random points in the first layers, and points just
// outside the hull. A miss is a different answer (inside/outside, or a cell that does not hold
// the point).
void BM_MissCount(benchmark::State& st) {
  im::BlockSpec s;
  s.nx = s.ny = s.nz = 10;
  s.jitter = 0.1;
  s.first_layer = 1.0 / 10 / 1000;
  const im::UnstructuredMesh m = im::buildMesh(im::blockMesh(s), im::MeshOptions{{}, "", 1, 1, 1, {}, {}});
  const im::CellLocator loc(m);
  std::vector<im::Vec3> pts;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (std::int32_t n = 0; n < m.nodeCount(); ++n) pts.push_back(m.node(n));
  for (std::int32_t c = 0; c < m.cellCount(); ++c)
    for (int fc = 0; fc < m.faceCount(c); ++fc) {
      std::int32_t fn[4];
      const int k = m.faceNodes(c, fc, fn);
      im::Vec3 g{0, 0, 0};
      for (int i = 0; i < k; ++i)
        for (int a = 0; a < 3; ++a) g[a] += m.node(fn[i])[a] / k;
      const im::Vec3 e0 = m.node(fn[0]), e1 = m.node(fn[1]);
      pts.push_back(g);
      pts.push_back({0.5 * (e0[0] + e1[0]), 0.5 * (e0[1] + e1[1]), 0.5 * (e0[2] + e1[2])});
      if (im::UnstructuredMesh::isBoundary(m.neighbour(c, fc))) {
        for (auto& x : g) x = x < 1e-12 ? -1e-9 : (x > 1 - 1e-12 ? 1 + 1e-9 : x);
        pts.push_back(g);
      }
    }
  for (int i = 0; i < 10000; ++i) pts.push_back({U(rng), U(rng), std::pow(10.0, -7 + 5 * U(rng))});
  std::int64_t miss_find = 0, miss_pq = 0, miss_ray = 0, inside = 0;
  auto same = [&](const im::Location& a, const im::Location& ref, const im::Vec3& p) {
    if (a.status != ref.status) return false;
    return a.status != im::LocateStatus::Inside || a.cell == ref.cell ||
           loc.testCell(a.cell, p).status == im::LocateStatus::Inside;
  };
  for (auto _ : st) {
    miss_find = miss_pq = miss_ray = inside = 0;
    for (const im::Vec3& p : pts) {
      const im::Location ref = loc.findBruteForce(p);
      inside += ref.status == im::LocateStatus::Inside;
      const std::int32_t start = ref.status == im::LocateStatus::Inside ? ref.cell : loc.nearestCell(p);
      const std::int32_t hint = m.neighbour(start, 0) >= 0 ? m.neighbour(start, 0) : start;
      miss_find += !same(loc.find(p, hint), ref, p);
      miss_pq += !same(loc.findBvh(p, im::CellLocator::BvhQuery::PointQuery), ref, p);
      miss_ray += !same(loc.findBvh(p, im::CellLocator::BvhQuery::OccludedRay), ref, p);
    }
  }
  st.counters["points"] = double(pts.size());
  st.counters["inside"] = double(inside);
  st.counters["miss_find"] = double(miss_find);
  st.counters["miss_pointquery"] = double(miss_pq);
  st.counters["miss_occludedray"] = double(miss_ray);
}

}  // namespace

BENCHMARK(BM_WalkTrajectories)
    ->ArgsProduct({{5, 25, 100}, {0, 1}, {1, 0}})
    ->ArgNames({"step_pct", "stream", "cache"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ColdBvh)->Arg(0)->Arg(1);
BENCHMARK(BM_ColdBvhMany)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BvhTraversalOnly);
BENCHMARK(BM_MemoryLatency)->Arg(1)->Arg(4)->Arg(16)->Arg(256);
BENCHMARK(BM_BruteForce)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Kernel6Dof)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Kernel3Dof2D)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MissCount)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
