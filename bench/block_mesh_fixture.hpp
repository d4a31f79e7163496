#pragma once
// What mesh_bench and vtk_locator_bench share, so that both time the same mesh and points: a unit
// cube of n^3 hexahedra with interior nodes jittered by up to 0.15 of the spacing (n = 60 by
// default; ICETRAJ_MESH_BENCH_N, ICETRAJ_MESH_BENCH_JITTER change them), cut by x-slab into
// hexahedra, pyramids, wedges and tetrahedra (1,029,600 cells at n = 60), carrying a linear
// velocity field; our MeshFlowField on it; 65,536 random points in the cube (std::mt19937_64
// rng(1)). ICETRAJ_MESH_BENCH_CELLS=tetrahedra (hexahedra, wedges, pyramids) cuts every block the
// same way instead. Also the per-query counters and the cold-BVH benchmark bodies both run.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "mesh/block_mesh.hpp"
#include "mesh/cell_locator.hpp"
#include "mesh/mesh_flow.hpp"

namespace icetraj::bench {

struct BlockMeshFixture {
  int n = 60;
  std::shared_ptr<const mesh::UnstructuredMesh> mesh;
  std::unique_ptr<mesh::MeshFlowField> flow;
  double build_mesh_s = 0, build_bvh_s = 0;
  std::vector<mesh::Vec3> points;  // random points in the cube
};

/// The velocity field on the mesh: U = kFieldA + kFieldG x.
inline constexpr double kFieldA[3] = {3.0, 0.5, -0.2};
inline constexpr double kFieldG[3][3] = {{0.5, -0.2, 0.1}, {0.3, 0.1, -0.4}, {-0.1, 0.2, 0.05}};

inline BlockMeshFixture makeBlockMeshFixture() {
  BlockMeshFixture x;
  if (const char* e = std::getenv("ICETRAJ_MESH_BENCH_N")) x.n = std::max(2, std::atoi(e));
  mesh::BlockSpec s;
  s.nx = s.ny = s.nz = x.n;
  s.jitter = 0.15;
  if (const char* e = std::getenv("ICETRAJ_MESH_BENCH_JITTER")) s.jitter = std::atof(e);
  if (const char* e = std::getenv("ICETRAJ_MESH_BENCH_CELLS")) {  // one type instead of the x-slab mix
    const std::string t = e;
    s.mix = t == "hexahedra"    ? mesh::BlockMix::Hexahedra
            : t == "pyramids"   ? mesh::BlockMix::Pyramids
            : t == "wedges"     ? mesh::BlockMix::Wedges
            : t == "tetrahedra" ? mesh::BlockMix::Tetrahedra
                                : mesh::BlockMix::Mixed;
  }
  s.seed = 2005;
  const auto t0 = std::chrono::steady_clock::now();
  mesh::RawMesh raw = mesh::blockMesh(s);
  mesh::addLinearField(raw, "U", 3, kFieldA, kFieldG, false);
  x.mesh = std::make_shared<const mesh::UnstructuredMesh>(mesh::buildMesh(raw));
  const auto t1 = std::chrono::steady_clock::now();
  x.flow = std::make_unique<mesh::MeshFlowField>(x.mesh);
  const auto t2 = std::chrono::steady_clock::now();
  x.build_mesh_s = std::chrono::duration<double>(t1 - t0).count();
  x.build_bvh_s = std::chrono::duration<double>(t2 - t1).count();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  x.points.resize(1 << 16);
  for (auto& p : x.points) p = {U(rng), U(rng), U(rng)};
  return x;
}

/// Items processed and the ns_per_query counter.
inline void perQuery(benchmark::State& st, double queries) {
  st.SetItemsProcessed(std::int64_t(queries));
  st.counters["ns_per_query"] =
      benchmark::Counter(queries * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

/// One query per benchmark iteration, query(p) at the fixture's random points in turn, then the
/// per-query counters.
template <class Query>
inline void queryEachPoint(benchmark::State& st, const BlockMeshFixture& f, Query&& query) {
  std::size_t i = 0;
  double queries = 0;
  for (auto _ : st) {
    query(f.points[i++ & (f.points.size() - 1)]);
    queries += 1;
  }
  perQuery(st, queries);
}

/// Interpolated velocity at a located point, summed: what MeshFlowField::sample does (from the
/// node records the locator has just read).
inline double interpolate(const mesh::UnstructuredMesh& m, const mesh::Location& L) {
  if (L.status != mesh::LocateStatus::Inside) return 0;
  const std::int32_t* nd = m.cellNodeSlots(L.cell);
  double u = 0, v = 0, w = 0;
  for (int k = 0; k < L.nodes; ++k) {
    const double* r = m.nodeRecords() + mesh::UnstructuredMesh::kRecord * std::ptrdiff_t(nd[k]);
    u += L.weights[k] * r[3], v += L.weights[k] * r[4], w += L.weights[k] * r[5];
  }
  return u + v + w;
}

/// Cell count and bytes per cell of the mesh and of the BVH.
inline void memoryCounters(benchmark::State& st, const BlockMeshFixture& f) {
  const double cells = f.mesh->cellCount();
  st.counters["cells"] = cells;
  st.counters["mesh_B_per_cell"] = double(f.mesh->memoryBytes()) / cells;
  st.counters["bvh_B_per_cell"] = double(f.flow->locator().bvhBytes()) / cells;
  st.counters["total_B_per_cell"] = double(f.mesh->memoryBytes() + f.flow->locator().bvhBytes()) / cells;
}

/// Cold BVH queries at the random points, then the interpolation: rtcPointQuery (Arg 0) or the
/// zero-length occluded ray (Arg 1).
inline void coldBvhQueries(benchmark::State& st, const BlockMeshFixture& f) {
  const auto q = st.range(0) == 0 ? mesh::CellLocator::BvhQuery::PointQuery : mesh::CellLocator::BvhQuery::OccludedRay;
  const mesh::CellLocator& loc = f.flow->locator();
  double sum = 0;
  std::int64_t miss = 0;
  queryEachPoint(st, f, [&](const mesh::Vec3& p) {
    const mesh::Location L = loc.findBvh(p, q);
    miss += L.status != mesh::LocateStatus::Inside;
    sum += interpolate(*f.mesh, L);
  });
  benchmark::DoNotOptimize(sum);
  st.counters["misses"] = double(miss);
  st.counters["build_mesh_s"] = f.build_mesh_s;
  st.counters["build_bvh_s"] = f.build_bvh_s;
  memoryCounters(st, f);
}

/// (b') All the fixture's points located and interpolated at once, MeshFlowField::sampleScattered
/// (in the points' Morton order), on Arg(0) OpenMP threads: ns per point (wall).
inline void coldBvhMany(benchmark::State& st, const BlockMeshFixture& f) {
  const std::size_t n = f.points.size();
  std::vector<double> x(n), y(n), z(n), u(n), v(n), w(n);
  std::vector<std::uint8_t> flag(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = f.points[i][0], y[i] = f.points[i][1], z[i] = f.points[i][2];
  kernel::FlowQuery q;
  q.n = n;
  q.x = x.data(), q.y = y.data(), q.z = z.data();
  q.u = u.data(), q.v = v.data(), q.w = w.data(), q.flag = flag.data();
  const int threads_before = omp_get_max_threads();
  omp_set_num_threads(int(st.range(0)));
  double queries = 0;
  for (auto _ : st) {
    f.flow->sampleScattered(q);
    benchmark::DoNotOptimize(u.data());
    queries += double(n);
  }
  omp_set_num_threads(threads_before);
  std::int64_t miss = 0;
  for (std::uint8_t fl : flag) miss += fl != kernel::kFlowOk;
  perQuery(st, queries);
  st.counters["misses"] = double(miss);
  st.counters["threads"] = double(st.range(0));
  memoryCounters(st, f);
}

}  // namespace icetraj::bench
