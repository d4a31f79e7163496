#pragma once
// The mixed-element unstructured mesh the flowfield samples: 2D (triangles, quads) or 3D
// (tetrahedra, pyramids, wedges, hexahedra, mixed), VTK node order, nodes and velocity as
// structure-of-arrays, flat connectivity with offsets, and cell-to-cell face adjacency with
// boundary faces tagged by their boundary name. buildMesh() turns a reader's RawMesh into one,
// checking it once so that nothing downstream has to.
#include <cstddef>
#include <cstdint>
#include <new>
#include <string>
#include <vector>

#include "kernel/types.hpp"
#include "mesh/raw_mesh.hpp"

namespace icetraj::mesh {

using kernel::Vec3;

namespace detail {
/// Asks the kernel to back [p, p + bytes) with transparent huge pages (madvise MADV_HUGEPAGE),
/// unless the environment says ICETRAJ_HUGEPAGES=0. A no-op where THP is off or unsupported.
void adviseHugePages(void* p, std::size_t bytes);
struct MeshBuild;  // buildMesh's phases (detail/mesh_build.hpp)
}  // namespace detail

/// std::allocator with cache-line alignment (the node records below are one line each). Arrays of
/// 4 MiB or more are aligned to 2 MiB and advised onto huge pages: a point query reads a cell's
/// node slots and records at random in arrays of tens of MiB, and with 4 KiB pages each of those
/// reads also misses the TLB (mesh_bench on a 1M-cell mesh: cold BVH queries and the scattered
/// walk about 12% faster with huge pages; ICETRAJ_HUGEPAGES=0 compares).
template <class T>
struct CacheLineAllocator {
  using value_type = T;
  static constexpr std::align_val_t kAlign{64};
  static constexpr std::size_t kHugePage = std::size_t(2) << 20;
  CacheLineAllocator() = default;
  template <class U>
  CacheLineAllocator(const CacheLineAllocator<U>&) noexcept {}
  static bool onHugePages(std::size_t bytes) { return bytes >= 2 * kHugePage; }
  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (!onHugePages(bytes)) return static_cast<T*>(::operator new(bytes, kAlign));
    const std::size_t whole = (bytes + kHugePage - 1) / kHugePage * kHugePage;  // madvise takes whole pages
    void* p = ::operator new(whole, std::align_val_t{kHugePage});
    detail::adviseHugePages(p, whole);
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (onHugePages(n * sizeof(T)))
      ::operator delete(p, std::align_val_t{kHugePage});
    else
      ::operator delete(p, kAlign);
  }
  template <class U>
  bool operator==(const CacheLineAllocator<U>&) const noexcept {
    return true;
  }
};

/// CFD axes -> airplane axes: p_air = R (scale * length_scale * p_cfd) + translate,
/// v_air = R (velocity_scale * v_cfd) (the geometric scale does not scale velocities).
struct MeshTransform {
  double scale = 1.0;
  /// Degrees, [rz, ry, rx]: R = Rz(rz) Ry(ry) Rx(rx), i.e. the z-y-x (yaw, pitch, roll) sequence
  /// about the rotating axes: first about z, then the new y, then the newest x. 2D meshes accept
  /// rz only.
  Vec3 rotate_deg{0, 0, 0};
  Vec3 translate{0, 0, 0};  // m, airplane axes, applied after the rotation
};

/// Where a mesh's fields come from (MeshOptions::data): point (node) data, cell data, or auto.
enum class FieldSource : std::uint8_t { Auto, Point, Cell };

/// What buildMesh() takes from a RawMesh and how it converts it.
struct MeshOptions {
  /// One vector field (2 or 3 components) or three scalar fields [Ux, Uy, Uz], node or cell data
  /// (`data` says which when both have the name). Empty: zero velocity (geometry only).
  std::vector<std::string> velocity{"U"};
  std::string density;          // optional field: local density; empty: none
  double length_scale = 1.0;    // m per mesh length unit
  double velocity_scale = 1.0;  // m/s per mesh velocity unit
  double density_scale = 1.0;   // kg/m^3 per mesh density unit
  MeshTransform transform;
  /**
   * Boundary names that are walls (impacts). Every name must exist in the mesh.
   * Empty: the boundaries whose name contains "wall" (case-insensitive); if none does, every named
   * boundary except those whose name contains farfield, far_field, far-field, inlet, outlet,
   * inflow, outflow, freestream, symmetry or periodic. Hull faces that no boundary set names
   * (boundary "boundary") are never walls by default.
   */
  std::vector<std::string> walls;
  /// Renumber cells along a Morton curve and nodes in order of first use, for memory locality of
  /// point location (2-3x faster on large meshes). Cell indices then differ from the file's:
  /// UnstructuredMesh::fileCellId(c) maps back (use it for anything a user reads).
  bool reorder = true;
  /// Warn of nodes faster than 5x the median node speed. Off where the caller checks the speeds
  /// against a freestream it knows (io's makeFlow does, with flowfield.freestream), so that one
  /// node is not warned about twice.
  bool warn_fast_nodes = true;
  /// false: `walls` names every wall, and an empty list none (no default rule): for a host that
  /// says which of its boundaries are walls.
  bool default_walls = true;
  /// Which of a file's fields to take when a name is both node and cell data (flowfield.data).
  /// Auto and Point: the node data; Cell: the cell data, averaged to the nodes. Auto takes a
  /// field that is only cell data; Point refuses it, and Cell a field that is only node data
  /// (InputError naming the field and the file). Cell data is averaged (see buildMesh) only when
  /// it is taken, and a warning (warnings()) then names the field and the method, once per field.
  FieldSource data = FieldSource::Auto;
};

/**
 * A checked mixed-element mesh. Node coordinates in m and velocities in m/s, both in airplane
 * axes (MeshOptions::transform applied). Cells keep VTK node order with a positive Jacobian.
 *
 * Face adjacency: neighbour(c, f) for the local faces of elements::faces(cellType(c)) is the cell
 * across face f, or, on the hull, -1 - b with b the boundary index (boundaryName(b)).
 * @warning Indices are int32: at most 2^31 - 1 nodes, cells and connectivity entries.
 */
class UnstructuredMesh {
 public:
  static constexpr int kFaceSlots = 6;  // neighbour slots per cell (the most faces of any type)

  UnstructuredMesh() = default;

  /// 2 (x-y plane, z = 0) or 3.
  int dimension() const { return dim_; }
  std::int32_t nodeCount() const { return static_cast<std::int32_t>(x_.size()); }
  std::int32_t cellCount() const { return static_cast<std::int32_t>(type_.size()); }
  /// The file the mesh came from (for messages).
  const std::string& source() const { return source_; }
  /// Non-fatal findings of buildMesh() (isolated nodes, reoriented cell types, ...).
  const std::vector<std::string>& warnings() const { return warnings_; }

  // ---- nodes (SoA) ------------------------------------------------------------------------
  const double* x() const { return x_.data(); }  // m, airplane axes
  const double* y() const { return y_.data(); }
  const double* z() const { return z_.data(); }
  const double* u() const { return u_.data(); }  // m/s, airplane axes
  const double* v() const { return v_.data(); }
  const double* w() const { return w_.data(); }
  bool hasDensity() const { return !rho_.empty(); }
  const double* rho() const { return rho_.empty() ? nullptr : rho_.data(); }  // kg/m^3
  Vec3 node(std::int32_t n) const { return {x_[n], y_[n], z_[n]}; }
  Vec3 nodeVelocity(std::int32_t n) const { return {u_[n], v_[n], w_[n]}; }
  /// The mesh node of the RawMesh's node n (MeshOptions::reorder renumbers the nodes).
  std::int32_t meshNode(std::int64_t n) const { return node_of_file_.empty() ? std::int32_t(n) : node_of_file_[n]; }

  // ---- a new solution on the same mesh --------------------------------------------------------
  /// Replaces every node velocity: uvw holds u, v, w (m/s, airplane axes) per node, interleaved,
  /// in the RawMesh's node order (3 nodeCount() values). The geometry, the cells and the node
  /// records' coordinates stay as they are. InputError naming the index of a non-finite value or
  /// the wrong length (nothing is changed then).
  void setNodeVelocity(const double* uvw, std::size_t count);
  /// Replaces (or adds) the node density: rho (kg/m^3, > 0) per node in the RawMesh's order.
  void setNodeDensity(const double* rho, std::size_t count);

  // ---- cells ------------------------------------------------------------------------------
  CellType cellType(std::int32_t c) const { return type_[c]; }
  int cellNodeCount(std::int32_t c) const { return offset_[c + 1] - offset_[c]; }
  const std::int32_t* cellNodes(std::int32_t c) const { return conn_.data() + offset_[c]; }
  /// The file's own number of cell c (for messages and output): RawMesh::cell_ids when given,
  /// else the cell's index in the RawMesh (MeshOptions::reorder renumbers the cells).
  std::int64_t fileCellId(std::int32_t c) const { return file_cell_id_.empty() ? c : file_cell_id_[c]; }
  /// Node coordinates of cell c into X (cellNodeCount(c) rows).
  void gatherNodes(std::int32_t c, double (*X)[3]) const;
  double cellVolume(std::int32_t c) const;  // area in 2D
  Vec3 cellCentroid(std::int32_t c) const;  // node average
  const CellType* types() const { return type_.data(); }

  // ---- copies for point location --------------------------------------------------------------
  // On a mesh larger than the caches, locating and interpolating is a chain of dependent misses
  // (cell -> offset -> connectivity -> six node arrays). These copies shorten it: a cell's node
  // list is found from its index alone, and one cache line holds all a query reads of a node.
  static constexpr int kRecord = 8;  // doubles per node record
  /// Node n's record at kRecord * n, 64-byte aligned: x, y, z, u, v, w, rho (0 without density), 0.
  const double* nodeRecords() const { return rec_.data(); }
  /// The nodes of cell c in kMaxCellNodes slots (those beyond cellNodeCount(c) repeat node 0).
  static constexpr int kMaxCellNodes = 8;
  const std::int32_t* cellNodeSlots(std::int32_t c) const { return slots_.data() + std::size_t(c) * kMaxCellNodes; }
  const std::int32_t* offsets() const { return offset_.data(); }
  const std::int32_t* connectivity() const { return conn_.data(); }

  // ---- faces and boundaries -----------------------------------------------------------------
  int faceCount(std::int32_t c) const;
  /// Cell across local face f of c, or -1 - b on boundary b.
  std::int32_t neighbour(std::int32_t c, int f) const { return nbr_[std::size_t(c) * kFaceSlots + f]; }
  const std::int32_t* neighbours() const { return nbr_.data(); }
  static bool isBoundary(std::int32_t nb) { return nb < 0; }
  static int boundaryIndex(std::int32_t nb) { return -1 - nb; }
  /// Global node ids of local face f of c (returns the count: 2, 3 or 4).
  int faceNodes(std::int32_t c, int f, std::int32_t* nodes) const;
  int boundaryCount() const { return static_cast<int>(boundary_names_.size()); }
  const std::string& boundaryName(int b) const { return boundary_names_[b]; }
  bool isWall(int b) const { return b >= 0 && b < boundaryCount() && boundary_wall_[b] != 0; }
  /// Index of the boundary with that name, or -1.
  int findBoundary(const std::string& name) const;
  /// Number of hull faces tagged with boundary b.
  std::int64_t boundaryFaceCount(int b) const { return boundary_faces_[b]; }

  /// Axis-aligned bounds of all nodes.
  Vec3 lower() const { return lo_; }
  Vec3 upper() const { return hi_; }
  /// Heap bytes held by the mesh arrays.
  std::size_t memoryBytes() const;

 private:
  friend struct detail::MeshBuild;
  std::string source_;
  int dim_ = 3;
  std::vector<double> x_, y_, z_, u_, v_, w_, rho_;
  std::vector<double, CacheLineAllocator<double>> rec_;  // node records
  std::vector<std::int32_t, CacheLineAllocator<std::int32_t>> slots_;  // cell node slots
  std::vector<CellType> type_;
  std::vector<std::int32_t> offset_{0}, conn_;
  std::vector<std::int64_t> file_cell_id_;
  std::vector<std::int32_t> node_of_file_;  // RawMesh node -> mesh node (empty: the same)
  std::vector<std::int32_t, CacheLineAllocator<std::int32_t>> nbr_;  // kFaceSlots per cell
  std::vector<std::string> boundary_names_;
  std::vector<std::uint8_t> boundary_wall_;
  std::vector<std::int64_t> boundary_faces_;
  std::vector<std::string> warnings_;
  Vec3 lo_{0, 0, 0}, hi_{0, 0, 0};
};

/**
 * Checks and converts a reader's mesh.
 *
 * Cell-centred fields (RawMesh::cell_data) become node values by the volume-weighted average of
 * the cells around each node, f_n = sum_c V_c f_c / sum_c V_c. That is exact for constant fields
 * and, on a locally uniform (symmetric) mesh, for linear fields at interior nodes; elsewhere it is
 * first order: at boundary nodes the average sits at the centroid of the adjacent cells, half a cell
 * inside, and everywhere it smooths gradients over two cells (peaks and shear layers lose amplitude
 * of order h^2 f''). Prefer node data when the solver can write it. Each field so averaged is named
 * in a warning; MeshOptions::data chooses between a file's node and cell data of one name.
 *
 * Orientation: a cell type whose cells all have negative Jacobians uses the mirrored node order
 * (e.g. gmsh prisms written as VTK wedges, a 2D mesh with clockwise cells); those cells are
 * reordered and a warning is added. Otherwise a cell with a negative or mixed-sign corner Jacobian
 * is an error.
 *
 * @throws InputError naming RawMesh::source and the cell (file cell id) or node (0-based) at fault:
 *   node index out of range, non-finite coordinates or field values, inverted or zero-volume cells,
 *   mixed 2D/3D cells, wrong node counts, faces shared by more than two cells, unknown fields or
 *   wall names, a field that is not the kind MeshOptions::data asks for. Isolated nodes and boundary-set faces that are not on the hull only warn.
 */
UnstructuredMesh buildMesh(const RawMesh& raw, const MeshOptions& options = {});

}  // namespace icetraj::mesh
