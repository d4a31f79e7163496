#pragma once
// Element integrals of the potential solver (potential.cpp): the quadrature of every linear cell
// type in VTK's parametric coordinates (mesh/elements.hpp), with the physical shape-function
// gradients at each point. Simplices are P1 (one point: the gradients are constant); quads,
// hexahedra, wedges and pyramids are isoparametric with Gauss rules that integrate
// grad N_i |det J| exactly, so a linear potential is reproduced exactly (the patch test):
//   quad 2x2 and hexahedron 2x2x2 Gauss-Legendre; wedge: the 3-point degree-2 triangle rule times
//   2-point Gauss in t; pyramid: 2x2x2 Gauss in the collapsed-hexahedron coordinates (u, v, w),
//   xi = w/2 + (1-w) u, eta = w/2 + (1-w) v, zeta = w, where the rational pyramid's shape functions
//   are the trilinear (1-w)(1-u)(1-v), ..., w, and d(xi,eta,zeta) = (1-w)^2 du dv dw.
// Cells may come in either orientation: weights use |det J|. A cell whose det J vanishes or changes
// sign between quadrature points (degenerate or folded) is refused by the caller.
#include <cmath>
#include <cstdint>

#include "mesh/elements.hpp"
#include "mesh/raw_mesh.hpp"

namespace icetraj::flowgen::detail {

constexpr int kMaxQuadraturePoints = 8;

struct QuadratureRule {
  int count = 0;
  double xi[kMaxQuadraturePoints][3] = {};
  double weight[kMaxQuadraturePoints] = {};  // includes (1-w)^2 for the pyramid
};

/// The rule for a cell type (built once; see the file comment).
const QuadratureRule& quadratureRule(mesh::CellType t);

/// One quadrature point of a cell in physical space.
struct QuadraturePoint {
  double dv = 0;  // weight * |det J| (area in 2D, volume in 3D)
  double N[mesh::elements::kMaxNodes] = {};
  double grad[mesh::elements::kMaxNodes][3] = {};  // dN_i/dx (z component 0 in 2D)
};

enum class CellQuality : std::uint8_t { Valid, Degenerate, Folded };

/**
 * Calls f(const QuadraturePoint&) at each quadrature point of the cell with nodes X (nodeCount(t)
 * rows; 2D types use x, y). Returns Degenerate when |det J| is below 1e-12 of the cell's size^dim at
 * a point and Folded when det J changes sign, before calling f at all.
 */
template <class F>
CellQuality forEachQuadraturePoint(mesh::CellType t, const double (*X)[3], F&& f) {
  const QuadratureRule& rule = quadratureRule(t);
  const int n = mesh::nodeCount(t);
  const int dim = mesh::cellDimension(t);
  double size = 0;
  for (int i = 1; i < n; ++i)
    for (int a = 0; a < dim; ++a) size = std::fmax(size, std::fabs(X[i][a] - X[0][a]));
  const double det_floor = 1e-12 * std::pow(size, dim);
  QuadraturePoint qp[kMaxQuadraturePoints];
  int sign = 0;
  for (int q = 0; q < rule.count; ++q) {
    double dN[mesh::elements::kMaxNodes][3];
    mesh::elements::shapeDeriv(t, rule.xi[q], qp[q].N, dN);
    double J[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};  // dx_a / dxi_b (2D: the 2x2 block)
    for (int i = 0; i < n; ++i)
      for (int a = 0; a < dim; ++a)
        for (int b = 0; b < dim; ++b) J[a][b] += X[i][a] * dN[i][b];
    double inv[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    double det;
    if (dim == 2) {
      det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
      if (!(std::fabs(det) > det_floor)) return CellQuality::Degenerate;
      inv[0][0] = J[1][1] / det, inv[0][1] = -J[0][1] / det;
      inv[1][0] = -J[1][0] / det, inv[1][1] = J[0][0] / det;
    } else {
      const double c00 = J[1][1] * J[2][2] - J[1][2] * J[2][1];
      const double c01 = J[1][2] * J[2][0] - J[1][0] * J[2][2];
      const double c02 = J[1][0] * J[2][1] - J[1][1] * J[2][0];
      det = J[0][0] * c00 + J[0][1] * c01 + J[0][2] * c02;
      if (!(std::fabs(det) > det_floor)) return CellQuality::Degenerate;
      const double r = 1.0 / det;
      inv[0][0] = c00 * r, inv[1][0] = c01 * r, inv[2][0] = c02 * r;
      inv[0][1] = (J[0][2] * J[2][1] - J[0][1] * J[2][2]) * r;
      inv[1][1] = (J[0][0] * J[2][2] - J[0][2] * J[2][0]) * r;
      inv[2][1] = (J[0][1] * J[2][0] - J[0][0] * J[2][1]) * r;
      inv[0][2] = (J[0][1] * J[1][2] - J[0][2] * J[1][1]) * r;
      inv[1][2] = (J[0][2] * J[1][0] - J[0][0] * J[1][2]) * r;
      inv[2][2] = (J[0][0] * J[1][1] - J[0][1] * J[1][0]) * r;
    }
    const int s = det > 0 ? 1 : -1;
    if (sign != 0 && s != sign) return CellQuality::Folded;
    sign = s;
    qp[q].dv = rule.weight[q] * std::fabs(det);
    // grad N_i = J^-T dN_i/dxi (inv = J^-1, inv[b][a] = dxi_b/dx_a).
    for (int i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) {
        double g = 0;
        for (int b = 0; b < dim; ++b) g += dN[i][b] * inv[b][a];
        qp[q].grad[i][a] = a < dim ? g : 0.0;
      }
  }
  for (int q = 0; q < rule.count; ++q) f(qp[q]);
  return CellQuality::Valid;
}

}  // namespace icetraj::flowgen::detail
