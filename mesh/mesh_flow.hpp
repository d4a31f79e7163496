#pragma once
// The CFD flowfield: kernel::FlowField on an UnstructuredMesh. Each active lane is located by a
// walk from its previous cell (the lane's cell hint) with the BVH as fallback, and the node
// velocity (and density) interpolated with the cell's shape functions (thesis section 3.1.4).
#include <cstdint>
#include <memory>

#include "kernel/flowfield.hpp"
#include "mesh/cell_locator.hpp"
#include "mesh/mesh.hpp"

namespace icetraj::mesh {

/// What a point outside the mesh (that did not leave through a wall) gets.
enum class OutsidePolicy : std::uint8_t {
  Stop,        // kFlowOutside: the kernel ends the fragment as left_domain
  Freestream,  // kFlowOk with MeshFlowOptions::freestream
};

struct MeshFlowOptions {
  OutsidePolicy outside = OutsidePolicy::Stop;
  Vec3 freestream{0, 0, 0};  // m/s, airplane axes (OutsidePolicy::Freestream)
  /// kg/m^3 for freestream lanes when the mesh has a density field; <= 0: the mean density over
  /// the nodes of the non-wall hull faces.
  double freestream_density = 0;
  CellLocator::Options locator;
};

/**
 * A flowfield sampled from a CFD solution on an unstructured mesh.
 *
 * sample(): for each active lane, locate(x, y, z) with hint q.cell[i] (written back), then
 *  - inside a cell: u, v, w (and rho when hasDensity()) interpolated, flag kFlowOk;
 *  - outside, behind a wall boundary face (the walk left the mesh through a wall): kFlowWall,
 *    velocity zero;
 *  - outside otherwise: kFlowOutside (velocity zero), or with OutsidePolicy::Freestream the
 *    freestream velocity (and density) and kFlowOk;
 *  - the inverse map failed in the cell that seems to hold the point: kFlowFailed, velocity zero.
 * For a point outside, q.cell[i] is set to the hull cell the search ended in, so that the next
 * query of a fragment moving nearby walks from there; boundaryAt() names the boundary crossed.
 * With q.cache (and q.cell, q.xi) a lane found inside its cached cell reads no mesh data; the
 * answers are those without it to round-off (the same cell for a point inside, xi to ~1e-12 and
 * the velocity to the same relative accuracy); a point outside gets the same flag, but the hull
 * cell it is left with may be another one of the same search's end.
 * Thread-safe: sample() may run concurrently on different queries.
 */
class MeshFlowField final : public kernel::FlowField {
 public:
  explicit MeshFlowField(UnstructuredMesh mesh, const MeshFlowOptions& options = {});
  explicit MeshFlowField(std::shared_ptr<const UnstructuredMesh> mesh, const MeshFlowOptions& options = {});
  ~MeshFlowField() override;

  void sample(const kernel::FlowQuery& q) const override;
  bool hasDensity() const override { return mesh_->hasDensity(); }
  /// 3D meshes: the lane's cell (its map and field as polynomials, detail/lane_cache.hpp) for a
  /// query with FlowQuery::cache, cell and xi; 2D: none.
  std::size_t laneCacheColumns() const override;

  /**
   * sample() for many scattered points with no hints (a probe, a field transfer): for each active
   * lane the answer sample() gives that point alone with no hint (cell -1), bit for bit, whatever
   * the other points; q.cell (optional) is output only, q.xi and q.cache are ignored. The points
   * are located and interpolated in their Morton order in the mesh's box, so that consecutive ones
   * share the BVH's nodes, cells and node records in cache (the order CellLocator::findMany
   * takes), on OpenMP threads, each taking runs of that order. The points need not be finite
   * (NaN: outside). For a 2D mesh z is read but ignored, as by sample().
   */
  void sampleScattered(const kernel::FlowQuery& q) const;
  /// sampleScattered() that also says, for each active lane, whether a cell holds the point
  /// (inside[i] = 1; 0 outside, or where the inverse map failed): with OutsidePolicy::Freestream
  /// the flag says kFlowOk either way.
  void sampleScattered(const kernel::FlowQuery& q, std::uint8_t* inside) const;
  /// The velocity sample() would give at p (flag and cell out when given).
  Vec3 velocityAt(const Vec3& p, std::int32_t hint = -1, std::uint8_t* flag = nullptr,
                  std::int32_t* cell = nullptr) const;
  /// The boundary index p lies behind (searching from hint), or, for a point inside a cell within
  /// 1e-6 (parametric) of one of its hull faces, that face's boundary; -1 otherwise or when not
  /// known. For impact tallies (mesh().boundaryName(b)) at an impact point located by the kernel.
  int boundaryAt(const Vec3& p, std::int32_t hint = -1) const;

  /// A hull face: local face `face` of `cell`, on boundary `boundary` (all -1: none).
  struct HullFace {
    int boundary = -1;
    std::int32_t cell = -1;
    int face = -1;
  };
  /// The hull face an impact point p lies on or behind (for the wall-impact tallies): as
  /// boundaryAt(), and of the hull faces of that boundary on the cell found, the one p is most
  /// outside of (or, inside a cell, within 1e-6 parametric of).
  HullFace hullFaceAt(const Vec3& p, std::int32_t hint = -1) const;

  /**
   * A new solution on the same mesh, as a host solver gives at each of its time levels:
   * UnstructuredMesh::setNodeVelocity (u, v, w per node in the RawMesh's order, m/s) or
   * setNodeDensity (which also renews freestreamDensity() when the options leave it to the mesh).
   * The mesh and the locator are kept. The field takes a new id(), so that no batch's lane cache
   * filled before (it holds its cells' velocity) is read again. Only for a field that owns its
   * mesh (made from an UnstructuredMesh, not a shared one: Error otherwise). Not thread-safe: no
   * sample() may run meanwhile.
   */
  void setNodeVelocity(const double* uvw, std::size_t count);
  void setNodeDensity(const double* rho, std::size_t count);

  const UnstructuredMesh& mesh() const { return *mesh_; }
  const CellLocator& locator() const { return *locator_; }
  const MeshFlowOptions& options() const { return opt_; }
  double freestreamDensity() const { return free_rho_; }

 private:
  void init();
  // The freestream density of a mesh with density: the options', or the mean over the nodes of
  // the non-wall hull faces (free_rho_).
  void setFreestreamDensity();
  // The mesh this field made and may change (setNodeVelocity); null when it shares one.
  UnstructuredMesh* own_mesh_ = nullptr;
  // sample() with q.cache: lanes still in their cached cell are settled from the cache, four at a
  // time; the others are located as without it, and their new cell cached.
  void sampleCached(const kernel::FlowQuery& q) const;
  template <class Map>  // detail::CachedMap4 (3D meshes) or CachedMap2 (2D)
  void sampleCachedT(const kernel::FlowQuery& q) const;
  template <class Map>
  struct CachedPass;  // sampleCachedT's state and steps (mesh_flow.cpp)
  // lane i's answer into q; keep_xi: q carries Newton starts (FlowQuery::xi) to update
  void store(const kernel::FlowQuery& q, std::size_t i, const Location& L, bool keep_xi) const;
  std::shared_ptr<const UnstructuredMesh> mesh_;
  std::unique_ptr<CellLocator> locator_;
  MeshFlowOptions opt_;
  double free_rho_ = 0;
};

}  // namespace icetraj::mesh
