// UnstructuredMesh's queries (buildMesh, which makes one, is in mesh_build.cpp).
#include "mesh/mesh.hpp"

#include <sys/mman.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

#include "kernel/error.hpp"
#include "kernel/vec3.hpp"
#include "mesh/elements.hpp"

namespace icetraj::mesh {

void detail::adviseHugePages(void* p, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  static const bool off = [] {
    const char* e = std::getenv("ICETRAJ_HUGEPAGES");
    return e && e[0] == '0';
  }();
  if (!off) madvise(p, bytes, MADV_HUGEPAGE);  // (a refusal leaves 4 KiB pages: nothing to report)
#else
  (void)p, (void)bytes;
#endif
}

namespace {

/// Cell volume (area in 2D) by Gauss quadrature that is exact for each type's det J.
double volumeOf(CellType t, const double (*X)[3]) {
  static const double g2[2] = {0.5 - 0.5 / std::sqrt(3.0), 0.5 + 0.5 / std::sqrt(3.0)};
  switch (t) {
    case CellType::Triangle: {
      return 0.5 * ((X[1][0] - X[0][0]) * (X[2][1] - X[0][1]) - (X[1][1] - X[0][1]) * (X[2][0] - X[0][0]));
    }
    case CellType::Tetra: {
      const double xi[3] = {0.25, 0.25, 0.25};
      return elements::jacobianDet(t, X, xi) / 6;
    }
    case CellType::Quad: {
      double v = 0;
      for (double r : g2)
        for (double s : g2) {
          const double xi[3] = {r, s, 0};
          v += 0.25 * elements::jacobianDet(t, X, xi);
        }
      return v;
    }
    case CellType::Hexahedron: {
      double v = 0;
      for (double r : g2)
        for (double s : g2)
          for (double u : g2) {
            const double xi[3] = {r, s, u};
            v += 0.125 * elements::jacobianDet(t, X, xi);
          }
      return v;
    }
    case CellType::Wedge: {
      // triangle rule of degree 2 x 2-point Gauss: exact for det J (degree 2 in r, s and in t)
      static const double tp[3][2] = {{1.0 / 6, 1.0 / 6}, {2.0 / 3, 1.0 / 6}, {1.0 / 6, 2.0 / 3}};
      double v = 0;
      for (const auto& rs : tp)
        for (double u : g2) {
          const double xi[3] = {rs[0], rs[1], u};
          v += (1.0 / 6) * 0.5 * elements::jacobianDet(t, X, xi);
        }
      return v;
    }
    case CellType::Pyramid: {
      // In collapsed coordinates x = (1-t) B(r, s) + t X4, det = (1-t)^2 det[B_r, B_s, X4 - B]:
      // degree 2 in t and in r, s each, so 2-point Gauss is exact in all three.
      double v = 0;
      for (double r : g2)
        for (double s : g2)
          for (double u : g2) {
            const double N[4] = {(1 - r) * (1 - s), r * (1 - s), r * s, (1 - r) * s};
            const double dr[4] = {-(1 - s), 1 - s, s, -s}, ds[4] = {-(1 - r), -r, r, 1 - r};
            Vec3 B{0, 0, 0}, Br{0, 0, 0}, Bs{0, 0, 0};
            for (int k = 0; k < 4; ++k)
              for (int a = 0; a < 3; ++a) {
                B[a] += N[k] * X[k][a];
                Br[a] += dr[k] * X[k][a];
                Bs[a] += ds[k] * X[k][a];
              }
            const Vec3 apex{X[4][0], X[4][1], X[4][2]};
            v += 0.125 * (1 - u) * (1 - u) * kernel::det3(Br, Bs, kernel::sub(apex, B));
          }
      return v;
    }
    case CellType::Line: break;
  }
  return 0;
}

}  // namespace

// ---- UnstructuredMesh -----------------------------------------------------------------------

void UnstructuredMesh::gatherNodes(std::int32_t c, double (*X)[3]) const {
  const std::int32_t* nd = cellNodes(c);
  const int n = cellNodeCount(c);
  for (int k = 0; k < n; ++k) {
    X[k][0] = x_[nd[k]];
    X[k][1] = y_[nd[k]];
    X[k][2] = z_[nd[k]];
  }
}

double UnstructuredMesh::cellVolume(std::int32_t c) const {
  double X[elements::kMaxNodes][3];
  gatherNodes(c, X);
  return volumeOf(type_[c], X);
}

Vec3 UnstructuredMesh::cellCentroid(std::int32_t c) const {
  double X[elements::kMaxNodes][3];
  gatherNodes(c, X);
  const int n = cellNodeCount(c);
  Vec3 m{0, 0, 0};
  for (int k = 0; k < n; ++k)
    for (int a = 0; a < 3; ++a) m[a] += X[k][a] / n;
  return m;
}

int UnstructuredMesh::faceCount(std::int32_t c) const { return elements::faces(type_[c]).count; }

int UnstructuredMesh::faceNodes(std::int32_t c, int f, std::int32_t* nodes) const {
  const elements::FaceTable& ft = elements::faces(type_[c]);
  const std::int32_t* nd = cellNodes(c);
  for (int i = 0; i < ft.size[f]; ++i) nodes[i] = nd[ft.node[f][i]];
  return ft.size[f];
}

int UnstructuredMesh::findBoundary(const std::string& name) const {
  for (int b = 0; b < boundaryCount(); ++b)
    if (boundary_names_[b] == name) return b;
  return -1;
}

namespace {
/// "<what>: <count> values for <nodes> nodes (expected <want>)" unless count == want.
void checkNodeArray(const char* what, std::size_t count, std::size_t per_node, std::size_t nodes) {
  if (count != per_node * nodes)
    throw InputError(std::string(what) + ": " + std::to_string(count) + " values for " + std::to_string(nodes) +
                     " nodes (expected " + std::to_string(per_node * nodes) + ")");
}
/// "<what>[i] = <v> (node n): <why>" for the first value v at index i that is not ok(v).
template <class Ok>
void checkNodeValues(const char* what, const double* v, std::size_t count, std::size_t per_node, Ok&& ok,
                     const char* why) {
  for (std::size_t i = 0; i < count; ++i)
    if (!ok(v[i])) {
      std::ostringstream os;
      os << what << "[" << i << "] = " << v[i] << " (node " << i / per_node << "): " << why;
      throw InputError(os.str());
    }
}
}  // namespace

void UnstructuredMesh::setNodeVelocity(const double* uvw, std::size_t count) {
  const std::size_t nn = x_.size();
  checkNodeArray("u", count, 3, nn);
  checkNodeValues("u", uvw, count, 3, [](double v) { return std::isfinite(v); }, "not finite");
  for (std::size_t n = 0; n < nn; ++n) {
    const std::size_t k = std::size_t(meshNode(std::int64_t(n)));
    u_[k] = uvw[3 * n], v_[k] = uvw[3 * n + 1], w_[k] = uvw[3 * n + 2];
    double* r = &rec_[kRecord * k];
    r[3] = u_[k], r[4] = v_[k], r[5] = w_[k];
  }
}

void UnstructuredMesh::setNodeDensity(const double* rho, std::size_t count) {
  const std::size_t nn = x_.size();
  checkNodeArray("rho", count, 1, nn);
  checkNodeValues("rho", rho, count, 1, [](double v) { return v > 0 && std::isfinite(v); }, "must be > 0 and finite");
  rho_.resize(nn);
  for (std::size_t n = 0; n < nn; ++n) {
    const std::size_t k = std::size_t(meshNode(std::int64_t(n)));
    rho_[k] = rho[n];
    rec_[kRecord * k + 6] = rho[n];
  }
}

std::size_t UnstructuredMesh::memoryBytes() const {
  std::size_t b = 0;
  for (const auto* v : {&x_, &y_, &z_, &u_, &v_, &w_, &rho_}) b += v->capacity() * sizeof(double);
  b += rec_.capacity() * sizeof(double) + slots_.capacity() * sizeof(std::int32_t);
  b += type_.capacity() * sizeof(CellType);
  b += (offset_.capacity() + conn_.capacity() + nbr_.capacity()) * sizeof(std::int32_t);
  b += file_cell_id_.capacity() * sizeof(std::int64_t) + node_of_file_.capacity() * sizeof(std::int32_t);
  b += boundary_wall_.capacity() + boundary_faces_.capacity() * sizeof(std::int64_t);
  return b;
}

}  // namespace icetraj::mesh
