// The peer comparison (issue 3, "Benchmarks"): VTK's vtkStaticCellLocator against our locator on
// the mesh of mesh_bench (the same BlockSpec: n^3 jittered hexahedra, n = 60 by default, jitter
// 0.15, seed 2005, cut by x-slab into hexahedra, pyramids, wedges and tetrahedra: 1,029,600 cells;
// ICETRAJ_MESH_BENCH_N and ICETRAJ_MESH_BENCH_JITTER change it) and the same 65,536 random points
// (std::mt19937_64 rng(1), uniform in [0,1)^3). ns per locate-and-interpolate query for
//   BM_VtkFindCell    vtkStaticCellLocator::FindCell(x, tol2, vtkGenericCell*, pcoords, weights)
//                     with a caller-owned vtkGenericCell (cell bounds are cached by the static
//                     locator), then the node velocity interpolated with the returned weights,
//   BM_VtkFindCellMortonOrder  the same, the points taken in their Morton order,
//   BM_OursScattered  MeshFlowField::sampleScattered: all points at once, located in their Morton
//                     order (Arg 1: one thread, the peer of the row above; Arg 2: two),
//   BM_OursColdBvh    CellLocator::findBvh, rtcPointQuery (Arg 0) / zero-length ray (Arg 1), as
//                     mesh_bench's BM_ColdBvh,
//   BM_OursWalk       the walk from a hint: the cell of the point a quarter cell back along a
//                     random direction (where a particle moving to the point came from);
//                     CellLocator::find(p, hint) point by point (Arg 0) and MeshFlowField::sample
//                     in tiles of 128 lanes (Arg 1, what the integrator calls),
// and BM_Agreement: on the first 2,000 points, each answer against the brute-force double-precision
// reference (CellLocator::findBruteForce); a miss counts as wrong, and a different cell is right
// when our exact test (CellLocator::testCell) puts the point in it (points on shared faces).
// Counters: vtk_build_s (BuildLocator, VTK's SMP threads), vtk_locator_B_per_cell (heap bytes
// BuildLocator keeps, from mallinfo2: VTK has no memory query for the locator), vtk_grid_B_per_cell
// (vtkUnstructuredGrid::GetActualMemorySize), and ours as in mesh_bench.
// The VTK grid is made from the built UnstructuredMesh (VTK node order, cell types by VTK number,
// the same Morton cell order), so cell ids agree and both locators see the same memory layout.
// One thread for the queries. Build needs libvtk9-dev (bench/CMakeLists.txt). Run:
//   build/bench/vtk_locator_bench --benchmark_repetitions=3
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSMP.h>  // VTK_SMP_BACKEND (vtkSMPTools.h itself does not compile as C++20 with GCC 12)
#include <vtkSmartPointer.h>
#include <vtkStaticCellLocator.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <vector>

#include "bench/block_mesh_fixture.hpp"
#include "mesh/cell_locator.hpp"
#include "mesh/detail/morton.hpp"
#include "mesh/mesh_flow.hpp"

namespace ik = icetraj::kernel;
namespace im = icetraj::mesh;

namespace {

using icetraj::bench::interpolate;
using icetraj::bench::perQuery;

/// Our cell types to VTK's (the same numbers; spelled out so a renumbering cannot slip through).
int vtkType(im::CellType t) {
  switch (t) {
    case im::CellType::Tetra: return VTK_TETRA;         // 10
    case im::CellType::Pyramid: return VTK_PYRAMID;     // 14
    case im::CellType::Wedge: return VTK_WEDGE;         // 13
    case im::CellType::Hexahedron: return VTK_HEXAHEDRON;  // 12
    default: break;
  }
  std::fprintf(stderr, "vtk_locator_bench: unexpected cell type %d\n", int(t));
  std::abort();
}
static_assert(VTK_TETRA == 10 && VTK_PYRAMID == 14 && VTK_WEDGE == 13 && VTK_HEXAHEDRON == 12);

/// Heap bytes in use (all arenas plus mmapped blocks).
double heapBytes() {
  const struct mallinfo2 m = mallinfo2();
  return double(m.uordblks) + double(m.hblkhd);
}

/// mesh_bench's mesh, our locator and points (bench/block_mesh_fixture.hpp), and VTK's grid and
/// locator on the same mesh.
struct Fixture : icetraj::bench::BlockMeshFixture {
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  vtkSmartPointer<vtkStaticCellLocator> locator;
  const double* vel = nullptr;  // the grid's velocity, 3 per point
  double build_grid_s = 0, build_vtk_s = 0;
  double vtk_locator_bytes = 0, vtk_grid_bytes = 0;
  std::vector<std::int32_t> hints;    // per point: the cell a quarter cell back (BM_OursWalk)
};

Fixture& fixture() {
  static Fixture f = [] {
    Fixture x;
    static_cast<icetraj::bench::BlockMeshFixture&>(x) = icetraj::bench::makeBlockMeshFixture();

    // The vtkUnstructuredGrid: double points, 64-bit offsets and connectivity, node velocity "U".
    const im::UnstructuredMesh& m = *x.mesh;
    const auto t3 = std::chrono::steady_clock::now();
    vtkNew<vtkPoints> pts;
    pts->SetDataTypeToDouble();
    pts->SetNumberOfPoints(m.nodeCount());
    vtkNew<vtkDoubleArray> U;
    U->SetName("U");
    U->SetNumberOfComponents(3);
    U->SetNumberOfTuples(m.nodeCount());
    for (std::int32_t i = 0; i < m.nodeCount(); ++i) {
      pts->SetPoint(i, m.x()[i], m.y()[i], m.z()[i]);
      U->SetTuple3(i, m.u()[i], m.v()[i], m.w()[i]);
    }
    vtkNew<vtkIdTypeArray> offsets, conn;
    offsets->SetNumberOfValues(m.cellCount() + 1);
    conn->SetNumberOfValues(m.offsets()[m.cellCount()]);
    vtkNew<vtkUnsignedCharArray> types;
    types->SetNumberOfValues(m.cellCount());
    for (std::int32_t c = 0; c <= m.cellCount(); ++c) offsets->SetValue(c, m.offsets()[c]);
    for (std::int32_t k = 0; k < m.offsets()[m.cellCount()]; ++k) conn->SetValue(k, m.connectivity()[k]);
    for (std::int32_t c = 0; c < m.cellCount(); ++c)
      types->SetValue(c, static_cast<unsigned char>(vtkType(m.cellType(c))));
    vtkNew<vtkCellArray> cells;
    cells->SetData(offsets, conn);
    x.grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
    x.grid->SetPoints(pts);
    x.grid->SetCells(types, cells);
    x.grid->GetPointData()->AddArray(U);
    x.vel = U->GetPointer(0);
    const auto t4 = std::chrono::steady_clock::now();
    x.build_grid_s = std::chrono::duration<double>(t4 - t3).count();
    x.vtk_grid_bytes = double(x.grid->GetActualMemorySize()) * 1024.0;

    // The locator, built once, defaults otherwise (NumberOfCellsPerNode 10, automatic divisions).
    const double heap0 = heapBytes();
    const auto t5 = std::chrono::steady_clock::now();
    x.locator = vtkSmartPointer<vtkStaticCellLocator>::New();
    x.locator->SetDataSet(x.grid);
    x.locator->CacheCellBoundsOn();  // the static locator keeps the cell bounds in any case
    x.locator->BuildLocator();
    const auto t6 = std::chrono::steady_clock::now();
    x.build_vtk_s = std::chrono::duration<double>(t6 - t5).count();
    x.vtk_locator_bytes = heapBytes() - heap0;

    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> Ud(0.0, 1.0);
    x.points.resize(1 << 16);
    for (auto& p : x.points) p = {Ud(rng), Ud(rng), Ud(rng)};

    // Walk hints: the cell holding p - d, |d| a quarter of the cell size, random direction
    // (reflected into the cube); the previous position of a particle that moved to p.
    std::mt19937_64 rng2(11);
    std::normal_distribution<double> G(0.0, 1.0);
    const double step = 0.25 / x.n;
    x.hints.resize(x.points.size());
    for (std::size_t i = 0; i < x.points.size(); ++i) {
      double d[3] = {G(rng2), G(rng2), G(rng2)};
      const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      im::Vec3 q = x.points[i];
      for (int a = 0; a < 3; ++a) {
        q[a] -= step * d[a] / r;
        if (q[a] < 0) q[a] = -q[a];
        if (q[a] > 1) q[a] = 2 - q[a];
      }
      x.hints[i] = x.flow->locator().locate(q);
    }
    return x;
  }();
  return f;
}

/// VTK's answer: the cell (or -1) and the velocity interpolated with its weights.
struct VtkHit {
  vtkIdType cell = -1;
  double u[3] = {0, 0, 0};
};

inline VtkHit vtkLocate(const Fixture& f, const im::Vec3& p, vtkGenericCell* gc) {
  double x[3] = {p[0], p[1], p[2]}, pcoords[3], weights[8];
  VtkHit h;
  h.cell = f.locator->FindCell(x, 0.0, gc, pcoords, weights);
  if (h.cell >= 0) {
    vtkIdList* ids = gc->GetPointIds();
    const vtkIdType n = ids->GetNumberOfIds();
    for (vtkIdType k = 0; k < n; ++k) {
      const double* uk = f.vel + 3 * ids->GetId(k);
      h.u[0] += weights[k] * uk[0], h.u[1] += weights[k] * uk[1], h.u[2] += weights[k] * uk[2];
    }
  }
  return h;
}

void vtkCounters(benchmark::State& st) {
  const Fixture& f = fixture();
  const double cells = f.mesh->cellCount();
  int div[3];
  f.locator->GetDivisions(div);
  st.counters["cells"] = cells;
  st.counters["vtk_build_s"] = f.build_vtk_s;
  st.counters["vtk_locator_B_per_cell"] = f.vtk_locator_bytes / cells;
  st.counters["vtk_grid_B_per_cell"] = f.vtk_grid_bytes / cells;
  st.counters["vtk_grid_convert_s"] = f.build_grid_s;
  st.counters["vtk_bins"] = double(div[0]) * div[1] * div[2];
}

void oursCounters(benchmark::State& st) {
  const Fixture& f = fixture();
  icetraj::bench::memoryCounters(st, f);
  st.counters["build_mesh_s"] = f.build_mesh_s;
  st.counters["build_bvh_s"] = f.build_bvh_s;
}

// VTK: FindCell with a caller-owned vtkGenericCell, then the interpolation.
void BM_VtkFindCell(benchmark::State& st) {
  const Fixture& f = fixture();
  vtkNew<vtkGenericCell> gc;
  double sum = 0;
  std::int64_t miss = 0;
  icetraj::bench::queryEachPoint(st, f, [&](const im::Vec3& p) {
    const VtkHit h = vtkLocate(f, p, gc);
    miss += h.cell < 0;
    sum += h.u[0] + h.u[1] + h.u[2];
  });
  benchmark::DoNotOptimize(sum);
  st.counters["misses"] = double(miss);
  vtkCounters(st);
}

// VTK given the points in their Morton order (the order our sampleScattered locates them in), one
// thread: the peer of BM_OursScattered/1.
void BM_VtkFindCellMortonOrder(benchmark::State& st) {
  const Fixture& f = fixture();
  const std::size_t np = f.points.size();
  std::vector<double> x(np), y(np), z(np);
  for (std::size_t i = 0; i < np; ++i) x[i] = f.points[i][0], y[i] = f.points[i][1], z[i] = f.points[i][2];
  const im::Vec3 lo = f.mesh->lower(), hi = f.mesh->upper();
  const std::vector<std::size_t> order = im::detail::localityOrder(np, x.data(), y.data(), z.data(), lo.data(), hi.data(), 3);
  vtkNew<vtkGenericCell> gc;
  double sum = 0, queries = 0;
  std::int64_t miss = 0;
  std::size_t i = 0;
  for (auto _ : st) {
    const VtkHit h = vtkLocate(f, f.points[order[i++ & (np - 1)]], gc);
    miss += h.cell < 0;
    sum += h.u[0] + h.u[1] + h.u[2];
    queries += 1;
  }
  benchmark::DoNotOptimize(sum);
  perQuery(st, queries);
  st.counters["misses"] = double(miss);
  vtkCounters(st);
}

// Ours: all the points at once, MeshFlowField::sampleScattered (Morton order), on Arg threads
// (mesh_bench's BM_ColdBvhMany).
void BM_OursScattered(benchmark::State& st) { icetraj::bench::coldBvhMany(st, fixture()); }

// Ours: cold BVH queries at the same points, then the interpolation (mesh_bench's BM_ColdBvh).
void BM_OursColdBvh(benchmark::State& st) { icetraj::bench::coldBvhQueries(st, fixture()); }

// Ours: the walk from the hint cell (a quarter cell back) at the same points. Arg 0: find() and
// the interpolation point by point; Arg 1: MeshFlowField::sample on tiles of 128 lanes, the hints
// copied in before each tile (sample writes the found cells back).
void BM_OursWalk(benchmark::State& st) {
  const Fixture& f = fixture();
  const std::size_t np = f.points.size();
  double queries = 0, sum = 0;
  std::int64_t miss = 0;
  if (st.range(0) == 0) {
    const im::CellLocator& loc = f.flow->locator();
    std::size_t i = 0;
    for (auto _ : st) {
      const std::size_t k = i++ & (np - 1);
      const im::Location L = loc.find(f.points[k], f.hints[k]);
      miss += L.status != im::LocateStatus::Inside;
      sum += interpolate(*f.mesh, L);
      queries += 1;
    }
  } else {
    constexpr std::size_t kTile = 128;
    std::vector<double> x(np), y(np), z(np), u(kTile), v(kTile), w(kTile), rho(kTile);
    for (std::size_t i = 0; i < np; ++i) x[i] = f.points[i][0], y[i] = f.points[i][1], z[i] = f.points[i][2];
    std::vector<std::uint8_t> act(kTile, 1), flag(kTile);
    std::vector<std::int32_t> cell(kTile);
    std::size_t i0 = 0;
    for (auto _ : st) {
      std::copy_n(f.hints.data() + i0, kTile, cell.data());
      ik::FlowQuery q;
      q.n = kTile;
      q.x = x.data() + i0, q.y = y.data() + i0, q.z = z.data() + i0;
      q.active = act.data();
      q.u = u.data(), q.v = v.data(), q.w = w.data(), q.rho = rho.data();
      q.cell = cell.data();
      q.flag = flag.data();
      f.flow->sample(q);
      for (std::size_t k = 0; k < kTile; ++k) miss += flag[k] != ik::kFlowOk, sum += u[k] + v[k] + w[k];
      queries += kTile;
      i0 = (i0 + kTile) & (np - 1);
    }
  }
  benchmark::DoNotOptimize(sum);
  perQuery(st, queries);
  st.counters["misses"] = double(miss);
  oursCounters(st);
}

// Agreement with the brute-force reference on the first 2,000 points (computed once; repetitions
// report the same counts). Wrong: a miss, a hit where the reference finds nothing, or a cell that
// is neither the reference's nor one our exact test puts the point in (wrong_vtk_adjacent: of
// VTK's wrong cells, those sharing a node with the reference cell). vel_maxdiff: the largest
// |u_vtk - u_ours| (any component) where both found a cell.
void BM_Agreement(benchmark::State& st) {
  struct Counts {
    double points = 0, inside = 0, same_cell = 0, wrong_vtk = 0, wrong_vtk_adjacent = 0, miss_vtk = 0, wrong_pq = 0,
           wrong_ray = 0, wrong_walk = 0, vel_maxdiff = 0;
  };
  static const Counts c = [] {
    const Fixture& f = fixture();
    const im::CellLocator& loc = f.flow->locator();
    vtkNew<vtkGenericCell> gc;
    Counts r;
    const std::size_t n = std::min<std::size_t>(2000, f.points.size());
    auto ok = [&](bool inside, std::int32_t cell, const im::Location& ref, const im::Vec3& p) {
      const bool ref_in = ref.status == im::LocateStatus::Inside;
      if (inside != ref_in) return false;
      return !inside || cell == ref.cell || loc.testCell(cell, p).status == im::LocateStatus::Inside;
    };
    auto ours = [&](const im::Location& L, const im::Location& ref, const im::Vec3& p) {
      return ok(L.status == im::LocateStatus::Inside, L.cell, ref, p);
    };
    for (std::size_t i = 0; i < n; ++i) {
      const im::Vec3& p = f.points[i];
      const im::Location ref = loc.findBruteForce(p);
      const VtkHit h = vtkLocate(f, p, gc);
      const im::Location pq = loc.findBvh(p, im::CellLocator::BvhQuery::PointQuery);
      const im::Location ray = loc.findBvh(p, im::CellLocator::BvhQuery::OccludedRay);
      const im::Location walk = loc.find(p, f.hints[i]);
      r.points += 1;
      r.inside += ref.status == im::LocateStatus::Inside;
      r.same_cell += h.cell >= 0 && h.cell == ray.cell;
      r.miss_vtk += h.cell < 0;
      if (!ok(h.cell >= 0, std::int32_t(h.cell), ref, p)) {
        r.wrong_vtk += 1;
        // VTK accepts points up to ~1e-3 (parametric) outside a cell: a wrong cell that shares a
        // node with the reference cell is such a near-face acceptance.
        if (h.cell >= 0 && ref.status == im::LocateStatus::Inside) {
          const std::int32_t *a = f.mesh->cellNodes(std::int32_t(h.cell)), *b = f.mesh->cellNodes(ref.cell);
          bool shares = false;
          for (int j = 0; j < f.mesh->cellNodeCount(std::int32_t(h.cell)); ++j)
            for (int k = 0; k < f.mesh->cellNodeCount(ref.cell); ++k) shares = shares || a[j] == b[k];
          r.wrong_vtk_adjacent += shares;
        }
      }
      r.wrong_pq += !ours(pq, ref, p);
      r.wrong_ray += !ours(ray, ref, p);
      r.wrong_walk += !ours(walk, ref, p);
      if (h.cell >= 0 && ray.status == im::LocateStatus::Inside) {
        const std::int32_t* nd = f.mesh->cellNodes(ray.cell);
        double u[3] = {0, 0, 0};
        for (int k = 0; k < ray.nodes; ++k) {
          u[0] += ray.weights[k] * f.mesh->u()[nd[k]];
          u[1] += ray.weights[k] * f.mesh->v()[nd[k]];
          u[2] += ray.weights[k] * f.mesh->w()[nd[k]];
        }
        for (int a = 0; a < 3; ++a) r.vel_maxdiff = std::max(r.vel_maxdiff, std::fabs(u[a] - h.u[a]));
      }
    }
    return r;
  }();
  for (auto _ : st) benchmark::DoNotOptimize(c.points);
  st.counters["points"] = c.points;
  st.counters["inside_ref"] = c.inside;
  st.counters["same_cell_vtk_ours"] = c.same_cell;
  st.counters["miss_vtk"] = c.miss_vtk;
  st.counters["wrong_vtk"] = c.wrong_vtk;
  st.counters["wrong_vtk_adjacent"] = c.wrong_vtk_adjacent;
  st.counters["wrong_pointquery"] = c.wrong_pq;
  st.counters["wrong_occludedray"] = c.wrong_ray;
  st.counters["wrong_walk"] = c.wrong_walk;
  st.counters["vel_maxdiff"] = c.vel_maxdiff;
}

}  // namespace

BENCHMARK(BM_VtkFindCell);
BENCHMARK(BM_VtkFindCellMortonOrder);
BENCHMARK(BM_OursColdBvh)->Arg(0)->Arg(1);
BENCHMARK(BM_OursScattered)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OursWalk)->Arg(0)->Arg(1);
BENCHMARK(BM_Agreement)->Iterations(1)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("vtk_smp_backend", VTK_SMP_BACKEND);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
