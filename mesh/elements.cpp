#include "mesh/elements.hpp"

namespace icetraj::mesh::elements {

namespace {

constexpr double kTriRef[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
constexpr double kQuadRef[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
constexpr double kTetRef[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
constexpr double kHexRef[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                  {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
constexpr double kWedgeRef[6][3] = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}, {0, 1, 1}, {1, 0, 1}};
constexpr double kPyramidRef[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 1}};
constexpr double kLineRef[2][3] = {{0, 0, 0}, {1, 0, 0}};

constexpr double kTriCentre[3] = {1.0 / 3, 1.0 / 3, 0};
constexpr double kQuadCentre[3] = {0.5, 0.5, 0};
constexpr double kTetCentre[3] = {0.25, 0.25, 0.25};
constexpr double kHexCentre[3] = {0.5, 0.5, 0.5};
constexpr double kWedgeCentre[3] = {1.0 / 3, 1.0 / 3, 0.5};
constexpr double kPyramidCentre[3] = {0.5, 0.5, 0.25};
constexpr double kLineCentre[3] = {0.5, 0, 0};

}  // namespace

const double (*referenceNodes(CellType t))[3] {
  switch (t) {
    case CellType::Triangle: return kTriRef;
    case CellType::Quad: return kQuadRef;
    case CellType::Tetra: return kTetRef;
    case CellType::Hexahedron: return kHexRef;
    case CellType::Wedge: return kWedgeRef;
    case CellType::Pyramid: return kPyramidRef;
    case CellType::Line: return kLineRef;
  }
  return kLineRef;
}

const double* referenceCentre(CellType t) {
  switch (t) {
    case CellType::Triangle: return kTriCentre;
    case CellType::Quad: return kQuadCentre;
    case CellType::Tetra: return kTetCentre;
    case CellType::Hexahedron: return kHexCentre;
    case CellType::Wedge: return kWedgeCentre;
    case CellType::Pyramid: return kPyramidCentre;
    case CellType::Line: return kLineCentre;
  }
  return kLineCentre;
}

void shape(CellType t, const double* xi, double* N) {
  dispatch(t, [&](auto e) { decltype(e)::shape(xi, N); });
}

void shapeDeriv(CellType t, const double* xi, double* N, double (*dN)[3]) {
  dispatch(t, [&](auto e) { decltype(e)::shapeDeriv(xi, N, dN); });
}

double violation(CellType t, const double* xi, int* face) {
  return dispatch(t, [&](auto e) { return decltype(e)::violation(xi, face); });
}

void faceViolations(CellType t, const double* x, double* v) {
  switch (t) {
    case CellType::Triangle: v[0] = -x[1], v[1] = x[0] + x[1] - 1, v[2] = -x[0]; return;
    case CellType::Quad: v[0] = -x[1], v[1] = x[0] - 1, v[2] = x[1] - 1, v[3] = -x[0]; return;
    case CellType::Tetra: v[0] = -x[1], v[1] = x[0] + x[1] + x[2] - 1, v[2] = -x[0], v[3] = -x[2]; return;
    case CellType::Hexahedron:
      v[0] = -x[0], v[1] = x[0] - 1, v[2] = -x[1], v[3] = x[1] - 1, v[4] = -x[2], v[5] = x[2] - 1;
      return;
    case CellType::Wedge: v[0] = -x[2], v[1] = x[2] - 1, v[2] = -x[0], v[3] = x[0] + x[1] - 1, v[4] = -x[1]; return;
    case CellType::Pyramid: {
      const double a = x[0] - 0.5 * x[2], b = x[1] - 0.5 * x[2], q = 1 - x[2];
      v[0] = -x[2], v[1] = -b, v[2] = a - q, v[3] = b - q, v[4] = -a;
      return;
    }
    case CellType::Line: v[0] = -x[0], v[1] = x[0] - 1; return;
  }
}

void forwardMap(CellType t, const double (*X)[3], const double* xi, double* x) {
  double N[kMaxNodes];
  shape(t, xi, N);
  const int n = nodeCount(t);
  x[0] = x[1] = x[2] = 0;
  for (int k = 0; k < n; ++k)
    for (int a = 0; a < 3; ++a) x[a] += N[k] * X[k][a];
}

void jacobian(CellType t, const double (*X)[3], const double* xi, double (*J)[3]) {
  double N[kMaxNodes], dN[kMaxNodes][3];
  shapeDeriv(t, xi, N, dN);
  const int n = nodeCount(t), dim = cellDimension(t);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) J[a][b] = 0;
  for (int k = 0; k < n; ++k)
    for (int a = 0; a < dim; ++a)
      for (int b = 0; b < dim; ++b) J[a][b] += X[k][a] * dN[k][b];
  if (dim == 2) J[2][2] = 1;
}

double jacobianDet(CellType t, const double (*X)[3], const double* xi) {
  if (t == CellType::Line) return 0;  // lines are faces only; never evaluated as cells
  return dispatch(t, [&](auto e) { return jacobianDetOf<decltype(e)::kType>(X, xi); });
}

InverseResult inverseMap(CellType t, const double (*X)[3], const double* p) {
  InverseResult r;
  switch (t) {
    case CellType::Tetra:
      r.iterations = 0;
      r.status = tetBarycentric(X, p, r.xi) ? InverseStatus::Converged : InverseStatus::Singular;
      return r;
    case CellType::Triangle:
      r.iterations = 0;
      r.status = triBarycentric(X, p, r.xi) ? InverseStatus::Converged : InverseStatus::Singular;
      return r;
    case CellType::Quad: r.status = newtonInverse<CellType::Quad>(X, p, r.xi, &r.iterations); return r;
    case CellType::Hexahedron: r.status = newtonInverse<CellType::Hexahedron>(X, p, r.xi, &r.iterations); return r;
    case CellType::Wedge: r.status = newtonInverse<CellType::Wedge>(X, p, r.xi, &r.iterations); return r;
    case CellType::Pyramid: r.status = newtonInverse<CellType::Pyramid>(X, p, r.xi, &r.iterations); return r;
    case CellType::Line: break;
  }
  r.status = InverseStatus::Singular;
  return r;
}

}  // namespace icetraj::mesh::elements
