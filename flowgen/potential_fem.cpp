#include "flowgen/detail/potential_fem.hpp"

#include <cmath>

namespace icetraj::flowgen::detail {
namespace {

// Two-point Gauss-Legendre on [0, 1]: exact to degree 3.
const double kGauss2[2] = {0.5 - 0.5 / std::sqrt(3.0), 0.5 + 0.5 / std::sqrt(3.0)};

void add(QuadratureRule& r, double x, double y, double z, double w) {
  r.xi[r.count][0] = x, r.xi[r.count][1] = y, r.xi[r.count][2] = z;
  r.weight[r.count] = w;
  ++r.count;
}

QuadratureRule centroidRule(double x, double y, double z, double volume) {
  QuadratureRule r;
  add(r, x, y, z, volume);
  return r;
}

QuadratureRule quadRule() {
  QuadratureRule r;
  for (double s : kGauss2)
    for (double t : kGauss2) add(r, t, s, 0, 0.25);
  return r;
}

QuadratureRule hexRule() {
  QuadratureRule r;
  for (double u : kGauss2)
    for (double s : kGauss2)
      for (double t : kGauss2) add(r, t, s, u, 0.125);
  return r;
}

// Degree-2 triangle rule (edge-interior points 1/6, 2/3; weights 1/6 sum to the area 1/2) times
// 2-point Gauss in t.
QuadratureRule wedgeRule() {
  const double tri[3][2] = {{1.0 / 6, 1.0 / 6}, {2.0 / 3, 1.0 / 6}, {1.0 / 6, 2.0 / 3}};
  QuadratureRule r;
  for (double t : kGauss2)
    for (const auto& p : tri) add(r, p[0], p[1], t, (1.0 / 6) * 0.5);
  return r;
}

// Collapsed hexahedron (u, v, w) -> VTK pyramid (xi, eta, zeta); the weights carry (1 - w)^2.
QuadratureRule pyramidRule() {
  QuadratureRule r;
  for (double w : kGauss2)
    for (double v : kGauss2)
      for (double u : kGauss2) add(r, 0.5 * w + (1 - w) * u, 0.5 * w + (1 - w) * v, w, 0.125 * (1 - w) * (1 - w));
  return r;
}

}  // namespace

const QuadratureRule& quadratureRule(mesh::CellType t) {
  static const QuadratureRule tri = centroidRule(1.0 / 3, 1.0 / 3, 0, 0.5);
  static const QuadratureRule quad = quadRule();
  static const QuadratureRule tet = centroidRule(0.25, 0.25, 0.25, 1.0 / 6);
  static const QuadratureRule hex = hexRule();
  static const QuadratureRule wedge = wedgeRule();
  static const QuadratureRule pyramid = pyramidRule();
  switch (t) {
    case mesh::CellType::Triangle:
      return tri;
    case mesh::CellType::Quad:
      return quad;
    case mesh::CellType::Tetra:
      return tet;
    case mesh::CellType::Hexahedron:
      return hex;
    case mesh::CellType::Wedge:
      return wedge;
    case mesh::CellType::Pyramid:
      return pyramid;
    case mesh::CellType::Line:
      break;
  }
  static const QuadratureRule none;
  return none;
}

}  // namespace icetraj::flowgen::detail
