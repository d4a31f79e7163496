#include "mesh/raw_mesh.hpp"

namespace icetraj::mesh {

int nodeCount(CellType t) {
  switch (t) {
    case CellType::Line: return 2;
    case CellType::Triangle: return 3;
    case CellType::Quad: return 4;
    case CellType::Tetra: return 4;
    case CellType::Hexahedron: return 8;
    case CellType::Wedge: return 6;
    case CellType::Pyramid: return 5;
  }
  return 0;
}

int cellDimension(CellType t) {
  switch (t) {
    case CellType::Line: return 1;
    case CellType::Triangle:
    case CellType::Quad: return 2;
    default: return 3;
  }
}

const char* toString(CellType t) {
  switch (t) {
    case CellType::Line: return "line";
    case CellType::Triangle: return "triangle";
    case CellType::Quad: return "quad";
    case CellType::Tetra: return "tetra";
    case CellType::Hexahedron: return "hexahedron";
    case CellType::Wedge: return "wedge";
    case CellType::Pyramid: return "pyramid";
  }
  return "?";
}

}  // namespace icetraj::mesh
