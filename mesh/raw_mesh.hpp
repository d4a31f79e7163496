#pragma once
// What a CFD file reader hands over: nodes, cells (VTK cell types and node order), named node and
// cell fields, and named boundary face sets, exactly as the file has them (no unit conversion, no
// checks beyond the file's own consistency). mesh::buildMesh() turns it into an UnstructuredMesh.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace icetraj::mesh {

/// Cell types, numbered as VTK numbers them; node order is VTK's for every type.
enum class CellType : std::uint8_t {
  Line = 3,        // boundary faces of 2D meshes only
  Triangle = 5,
  Quad = 9,
  Tetra = 10,
  Hexahedron = 12,
  Wedge = 13,
  Pyramid = 14,
};

/// Nodes of a cell type (2, 3, 4, 4, 8, 6, 5).
int nodeCount(CellType t);
/// Topological dimension (1, 2 or 3).
int cellDimension(CellType t);
const char* toString(CellType t);

/// A field: `components` values per node (or per cell), interleaved.
struct Field {
  int components = 1;
  std::vector<double> values;
};

/// Faces of one named boundary (lines in 2D, triangles and quads in 3D).
struct BoundarySet {
  std::string name;
  std::vector<CellType> types;
  std::vector<std::int64_t> offsets{0};  // size faces + 1 into connectivity
  std::vector<std::int64_t> connectivity;  // 0-based node ids
};

struct RawMesh {
  std::string source;                 // the file, for error messages
  int dimension = 3;                  // 2 (x-y plane, z ignored) or 3
  std::vector<double> points;         // x, y, z per node (z = 0 in 2D)
  std::vector<CellType> types;        // per cell (2D: triangles, quads; 3D: tets, pyramids, wedges, hexes)
  std::vector<std::int64_t> offsets{0};   // size cells + 1 into connectivity
  std::vector<std::int64_t> connectivity; // 0-based node ids, VTK order
  std::vector<std::int64_t> cell_ids;     // optional: the file's own cell numbers (for messages); empty = 0..n-1
  std::map<std::string, Field> point_data;
  std::map<std::string, Field> cell_data;
  std::vector<BoundarySet> boundaries;

  std::size_t nodeCountTotal() const { return points.size() / 3; }
  std::size_t cellCount() const { return types.size(); }
};

}  // namespace icetraj::mesh
