#include "mesh/mesh.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <parallel/algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <numeric>
#include <sstream>

#include "kernel/error.hpp"
#include "mesh/detail/morton.hpp"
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

constexpr double kPi = 3.14159265358979323846;
// A corner Jacobian within this fraction of (cell diagonal)^dim of zero counts as zero volume.
// Aspect ratios up to ~1e6 in one direction (boundary-layer cells) stay well above it.
constexpr double kZeroVolumeRel = 1e-13;
constexpr std::int32_t kUnusedSlot = std::numeric_limits<std::int32_t>::min();
// Node speeds above this multiple of the median node speed are warned about.
constexpr double kFastNodeFactor = 5.0;

using Mat = double[3][3];

void rotation(const Vec3& deg, Mat R) {
  const double a = deg[0] * kPi / 180, b = deg[1] * kPi / 180, g = deg[2] * kPi / 180;
  const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b), cg = std::cos(g),
               sg = std::sin(g);
  const double Rz[3][3] = {{ca, -sa, 0}, {sa, ca, 0}, {0, 0, 1}};
  const double Ry[3][3] = {{cb, 0, sb}, {0, 1, 0}, {-sb, 0, cb}};
  const double Rx[3][3] = {{1, 0, 0}, {0, cg, -sg}, {0, sg, cg}};
  double T[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      T[i][j] = 0;
      for (int k = 0; k < 3; ++k) T[i][j] += Ry[i][k] * Rx[k][j];
    }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      R[i][j] = 0;
      for (int k = 0; k < 3; ++k) R[i][j] += Rz[i][k] * T[k][j];
    }
}

std::string lower(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s.empty() ? "none" : s;
}

/// det J at a cell's nodes, then at its centre (nodeCount + 1 values): the validity check.
template <CellType T>
void cornerAndCentreDetsOf(const double (*X)[3], double* det) {
  constexpr int k = elements::Element<T>::kNodes;
  const double(*ref)[3] = elements::referenceNodes(T);
  if constexpr (T == CellType::Tetra || T == CellType::Triangle) {
    // a simplex's Jacobian is constant: one evaluation is every point's, bit for bit
    det[0] = elements::jacobianDetOf<T>(X, ref[0]);
    for (int i = 1; i <= k; ++i) det[i] = det[0];
  } else {
    for (int i = 0; i < k; ++i) det[i] = elements::jacobianDetOf<T>(X, ref[i]);
    det[k] = elements::jacobianDetOf<T>(X, elements::referenceCentre(T));
  }
}
void cornerAndCentreDets(CellType t, const double (*X)[3], double* det) {
  if (t == CellType::Line) return;  // (refused before the check)
  elements::dispatch(t, [&](auto e) { cornerAndCentreDetsOf<decltype(e)::kType>(X, det); });
}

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
            double B[3] = {0, 0, 0}, Br[3] = {0, 0, 0}, Bs[3] = {0, 0, 0};
            for (int k = 0; k < 4; ++k)
              for (int a = 0; a < 3; ++a) {
                B[a] += N[k] * X[k][a];
                Br[a] += dr[k] * X[k][a];
                Bs[a] += ds[k] * X[k][a];
              }
            const double c[3] = {X[4][0] - B[0], X[4][1] - B[1], X[4][2] - B[2]};
            const double det = Br[0] * (Bs[1] * c[2] - Bs[2] * c[1]) - Br[1] * (Bs[0] * c[2] - Bs[2] * c[0]) +
                               Br[2] * (Bs[0] * c[1] - Bs[1] * c[0]);
            v += 0.125 * (1 - u) * (1 - u) * det;
          }
      return v;
    }
    case CellType::Line: break;
  }
  return 0;
}

/// Node permutation that mirrors a cell (reverses its orientation, keeps its topology).
void mirror(CellType t, std::int32_t* n) {
  switch (t) {
    case CellType::Triangle:
    case CellType::Tetra: std::swap(n[1], n[2]); break;
    case CellType::Quad:
    case CellType::Pyramid: std::swap(n[1], n[3]); break;
    case CellType::Hexahedron:
      std::swap(n[1], n[3]);
      std::swap(n[5], n[7]);
      break;
    case CellType::Wedge:
      std::swap(n[1], n[2]);
      std::swap(n[4], n[5]);
      break;
    case CellType::Line: break;
  }
}

struct FaceEntry {
  std::int32_t key[4];  // sorted node ids, INT32_MAX padded
  std::int32_t cell;
  std::int32_t local;
};

inline bool keyLess(const FaceEntry& a, const FaceEntry& b) {
  // Node ids are >= 0, so (key[0], key[1]) and (key[2], key[3]) packed into 64 bits compare in order.
  const auto hi = [](const FaceEntry& e) { return std::uint64_t(std::uint32_t(e.key[0])) << 32 | std::uint32_t(e.key[1]); };
  const auto lo = [](const FaceEntry& e) { return std::uint64_t(std::uint32_t(e.key[2])) << 32 | std::uint32_t(e.key[3]); };
  const std::uint64_t ha = hi(a), hb = hi(b);
  return ha != hb ? ha < hb : lo(a) < lo(b);
}
bool keyEqual(const FaceEntry& a, const FaceEntry& b) {
  return a.key[0] == b.key[0] && a.key[1] == b.key[1] && a.key[2] == b.key[2] && a.key[3] == b.key[3];
}

void makeKey(const std::int32_t* nodes, int n, std::int32_t* key) {
  for (int i = 0; i < 4; ++i) key[i] = i < n ? nodes[i] : std::numeric_limits<std::int32_t>::max();
  // A sorting network for the four ids (std::sort on 4 elements is a call and a loop per face).
  const auto order = [&](int i, int j) {
    if (key[j] < key[i]) std::swap(key[i], key[j]);
  };
  order(0, 1), order(2, 3), order(0, 2), order(1, 3), order(1, 2);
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

std::size_t UnstructuredMesh::memoryBytes() const {
  std::size_t b = 0;
  for (const auto* v : {&x_, &y_, &z_, &u_, &v_, &w_, &rho_}) b += v->capacity() * sizeof(double);
  b += rec_.capacity() * sizeof(double) + slots_.capacity() * sizeof(std::int32_t);
  b += type_.capacity() * sizeof(CellType);
  b += (offset_.capacity() + conn_.capacity() + nbr_.capacity()) * sizeof(std::int32_t);
  b += file_cell_id_.capacity() * sizeof(std::int64_t);
  b += boundary_wall_.capacity() + boundary_faces_.capacity() * sizeof(std::int64_t);
  return b;
}

// ---- buildMesh --------------------------------------------------------------------------------

UnstructuredMesh buildMesh(const RawMesh& raw, const MeshOptions& opt) {
  const std::string src = raw.source.empty() ? std::string("mesh") : raw.source;
  auto fail = [&](const std::string& msg) -> void { throw InputError(src + ": " + msg); };
  auto cellName = [&](std::size_t c) {
    std::ostringstream os;
    os << "cell " << (raw.cell_ids.size() == raw.types.size() ? raw.cell_ids[c] : std::int64_t(c)) << " ("
       << toString(raw.types[c]) << ")";
    return os.str();
  };

  // ---- sizes ----------------------------------------------------------------------------------
  if (raw.points.size() % 3 != 0) fail("points: " + std::to_string(raw.points.size()) + " values, not x, y, z triples");
  const std::size_t nn = raw.points.size() / 3, nc = raw.types.size();
  if (nc == 0) fail("the mesh has no cells");
  if (raw.offsets.size() != nc + 1)
    fail("offsets: " + std::to_string(raw.offsets.size()) + " entries for " + std::to_string(nc) +
         " cells (expected cells + 1)");
  if (raw.offsets.front() != 0 || raw.offsets.back() != std::int64_t(raw.connectivity.size()))
    fail("offsets do not span the connectivity (first " + std::to_string(raw.offsets.front()) + ", last " +
         std::to_string(raw.offsets.back()) + ", connectivity " + std::to_string(raw.connectivity.size()) + ")");
  constexpr std::size_t kMax = std::size_t(std::numeric_limits<std::int32_t>::max());
  if (nn >= kMax || nc >= kMax || raw.connectivity.size() >= kMax)
    fail("more than 2^31 - 1 nodes, cells or connectivity entries");
  if (!raw.cell_ids.empty() && raw.cell_ids.size() != nc)
    fail("cell_ids: " + std::to_string(raw.cell_ids.size()) + " ids for " + std::to_string(nc) + " cells");
  if (!(opt.length_scale > 0) || !std::isfinite(opt.length_scale)) fail("length scale must be > 0");
  if (!(opt.velocity_scale > 0) || !std::isfinite(opt.velocity_scale)) fail("velocity scale must be > 0");
  if (!(opt.transform.scale > 0) || !std::isfinite(opt.transform.scale)) fail("transform.scale must be > 0");

  // ---- cell types, dimension, node counts and indices ---------------------------------------
  int dim = 0;
  for (std::size_t c = 0; c < nc; ++c) {
    const CellType t = raw.types[c];
    const int k = nodeCount(t);
    if (k == 0) fail(cellName(c) + ": unknown cell type " + std::to_string(int(t)));
    if (t == CellType::Line) fail(cellName(c) + ": line cells belong in boundary sets, not in the cells");
    const int d = cellDimension(t);
    if (dim == 0) dim = d;
    if (d != dim)
      fail(cellName(c) + " is a " + std::to_string(d) + "D cell but cell " +
           std::string(raw.cell_ids.empty() ? "0" : std::to_string(raw.cell_ids[0])) + " is " + std::to_string(dim) +
           "D: mixed 2D/3D meshes are not supported");
    const std::int64_t a = raw.offsets[c], b = raw.offsets[c + 1];
    if (b - a != k) fail(cellName(c) + " has " + std::to_string(b - a) + " nodes, expected " + std::to_string(k));
    for (std::int64_t i = a; i < b; ++i) {
      const std::int64_t id = raw.connectivity[i];
      if (id < 0 || id >= std::int64_t(nn))
        fail(cellName(c) + " references node " + std::to_string(id) + ", out of range [0, " + std::to_string(nn) + ")");
      for (std::int64_t j = a; j < i; ++j)
        if (raw.connectivity[j] == id)
          fail(cellName(c) + " repeats node " + std::to_string(id) +
               " (a degenerate cell: write it as the lower cell type)");
    }
  }
  if (raw.dimension == 2 && dim == 3) fail("the mesh says it is 2D but its cells are 3D");

  UnstructuredMesh m;
  m.source_ = src;
  m.dim_ = dim;
  m.type_ = raw.types;
  m.offset_.resize(nc + 1);
  for (std::size_t c = 0; c <= nc; ++c) m.offset_[c] = static_cast<std::int32_t>(raw.offsets[c]);
  m.conn_.resize(raw.connectivity.size());
  for (std::size_t i = 0; i < raw.connectivity.size(); ++i) m.conn_[i] = static_cast<std::int32_t>(raw.connectivity[i]);
  m.file_cell_id_ = raw.cell_ids;

  // ---- nodes: finite, transformed --------------------------------------------------------------
  const MeshTransform& tf = opt.transform;
  if (dim == 2 && (tf.rotate_deg[1] != 0 || tf.rotate_deg[2] != 0))
    fail("transform.rotate_deg: a 2D mesh can only be rotated about z (got [" + std::to_string(tf.rotate_deg[0]) +
         ", " + std::to_string(tf.rotate_deg[1]) + ", " + std::to_string(tf.rotate_deg[2]) + "])");
  Mat R;
  rotation(tf.rotate_deg, R);
  const double gs = tf.scale * opt.length_scale;
  m.x_.resize(nn);
  m.y_.resize(nn);
  m.z_.resize(nn);
  for (std::size_t n = 0; n < nn; ++n) {
    const double* p = &raw.points[3 * n];
    const double pz = dim == 2 ? 0.0 : p[2];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(pz)) {
      std::ostringstream os;
      os << "node " << n << " has a non-finite coordinate (" << p[0] << ", " << p[1] << ", " << p[2] << ")";
      fail(os.str());
    }
    const double q[3] = {gs * p[0], gs * p[1], gs * pz};
    m.x_[n] = R[0][0] * q[0] + R[0][1] * q[1] + R[0][2] * q[2] + tf.translate[0];
    m.y_[n] = R[1][0] * q[0] + R[1][1] * q[1] + R[1][2] * q[2] + tf.translate[1];
    m.z_[n] = dim == 2 ? 0.0 : R[2][0] * q[0] + R[2][1] * q[1] + R[2][2] * q[2] + tf.translate[2];
  }

  // ---- cell validity: corner (and centre) Jacobians --------------------------------------------
  {
    constexpr int kTypes = 15;
    std::int64_t pos[kTypes] = {}, neg[kTypes] = {};
    std::int64_t first_neg[kTypes];
    std::fill(first_neg, first_neg + kTypes, -1);
    // The Jacobians in parallel (a third of loading a 1.4M-cell mesh on one thread); the verdicts
    // in cell order after, so that the first bad cell is the one reported whatever the threads.
    enum : std::int8_t { kPositive = 0, kNegative = 1, kZero = 2, kTwisted = 3 };
    std::vector<std::int8_t> verdict(nc), at(nc);
#pragma omp parallel for schedule(static)
    for (std::int64_t ci = 0; ci < std::int64_t(nc); ++ci) {
      const std::size_t c = std::size_t(ci);
      double X[elements::kMaxNodes][3];
      const CellType t = m.type_[c];
      m.gatherNodes(static_cast<std::int32_t>(c), X);
      const int k = nodeCount(t);
      double lo[3] = {X[0][0], X[0][1], X[0][2]}, hi[3] = {X[0][0], X[0][1], X[0][2]};
      for (int i = 1; i < k; ++i)
        for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], X[i][a]), hi[a] = std::max(hi[a], X[i][a]);
      const double diag2 =
          (hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]);
      const double eps = kZeroVolumeRel * (dim == 3 ? diag2 * std::sqrt(diag2) : diag2);
      int npos = 0, nneg = 0, nzero = 0, at_neg = -1, at_zero = -1;
      double dets[elements::kMaxNodes + 1];
      cornerAndCentreDets(t, X, dets);
      for (int i = 0; i <= k; ++i) {
        const double det = dets[i];
        if (det > eps)
          ++npos;
        else if (det < -eps)
          ++nneg, at_neg = at_neg < 0 ? i : at_neg;
        else
          ++nzero, at_zero = at_zero < 0 ? i : at_zero;
      }
      if (nzero > 0 || !(diag2 > 0)) {
        verdict[c] = kZero;
        at[c] = std::int8_t(at_zero);
      } else if (npos > 0 && nneg > 0) {
        verdict[c] = kTwisted;
        at[c] = std::int8_t(at_neg);
      } else {
        verdict[c] = nneg > 0 ? kNegative : kPositive;
        at[c] = -1;
      }
    }
    for (std::size_t c = 0; c < nc; ++c) {
      const CellType t = m.type_[c];
      const int k = nodeCount(t);
      if (verdict[c] == kZero) {
        const int at_zero = at[c];
        std::string where = at_zero == k ? std::string("its centre") : "its node " + std::to_string(at_zero);
        if (at_zero < k && at_zero >= 0)
          where += " (node id " + std::to_string(m.cellNodes(std::int32_t(c))[at_zero]) + ")";
        fail(cellName(c) + " has zero volume (its Jacobian vanishes at " + where + ")");
      }
      if (verdict[c] == kTwisted) {
        const int at_neg = at[c];
        const std::string where = at_neg == k ? std::string("its centre")
                                              : "local node " + std::to_string(at_neg) + " (node id " +
                                                    std::to_string(m.cellNodes(std::int32_t(c))[at_neg]) + ")";
        fail(cellName(c) + " is inverted or twisted: its Jacobian is negative at " + where + " and positive elsewhere");
      }
      const bool nneg = verdict[c] == kNegative;
      const int ti = int(t);
      if (nneg) {
        ++neg[ti];
        if (first_neg[ti] < 0) first_neg[ti] = std::int64_t(c);
      } else {
        ++pos[ti];
      }
    }
    for (int ti = 0; ti < kTypes; ++ti) {
      if (neg[ti] == 0) continue;
      if (pos[ti] > 0) {
        fail(cellName(std::size_t(first_neg[ti])) + " is inverted (negative Jacobian at every corner; " +
             std::to_string(neg[ti]) + " of " + std::to_string(neg[ti] + pos[ti]) + " " + toString(CellType(ti)) +
             " cells are)");
      }
      const CellType t = CellType(ti);
      for (std::size_t c = 0; c < nc; ++c)
        if (m.type_[c] == t) mirror(t, m.conn_.data() + m.offset_[c]);
      m.warnings_.push_back(src + ": all " + std::to_string(neg[ti]) + " " + toString(t) +
                            " cells have the mirrored node order (negative Jacobian); reordered to VTK's");
    }
  }

  // ---- isolated nodes ----------------------------------------------------------------------------
  std::vector<std::int32_t> cells_of_node_count(nn, 0);
  for (std::int32_t id : m.conn_) ++cells_of_node_count[id];
  {
    std::size_t isolated = 0, first = 0;
    for (std::size_t n = 0; n < nn; ++n)
      if (cells_of_node_count[n] == 0) first = isolated++ ? first : n;
    if (isolated)
      m.warnings_.push_back(src + ": " + std::to_string(isolated) + " isolated node" + (isolated > 1 ? "s" : "") +
                            " (in no cell), e.g. node " + std::to_string(first) + "; ignored");
  }
  m.lo_ = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           std::numeric_limits<double>::infinity()};
  m.hi_ = {-m.lo_[0], -m.lo_[1], -m.lo_[2]};
  for (std::size_t n = 0; n < nn; ++n) {
    if (cells_of_node_count[n] == 0) continue;
    const double p[3] = {m.x_[n], m.y_[n], m.z_[n]};
    for (int a = 0; a < 3; ++a) m.lo_[a] = std::min(m.lo_[a], p[a]), m.hi_[a] = std::max(m.hi_[a], p[a]);
  }

  // ---- fields ------------------------------------------------------------------------------------
  std::vector<double> volume;  // computed on first need
  auto volumes = [&]() -> const std::vector<double>& {
    if (volume.empty()) {
      volume.resize(nc);
      for (std::size_t c = 0; c < nc; ++c) volume[c] = m.cellVolume(std::int32_t(c));
    }
    return volume;
  };
  auto fieldList = [&]() {
    std::vector<std::string> pn, cn;
    for (const auto& kv : raw.point_data) pn.push_back(kv.first);
    for (const auto& kv : raw.cell_data) cn.push_back(kv.first);
    return "node fields: " + join(pn) + "; cell fields: " + join(cn);
  };
  // One component of a node or cell field as node values (cell data averaged by volume).
  auto nodeValues = [&](const std::string& name, int want_components, int component, std::vector<double>& out) -> int {
    const Field* f = nullptr;
    bool cell = false;
    if (auto it = raw.point_data.find(name); it != raw.point_data.end()) {
      f = &it->second;
    } else if (auto jt = raw.cell_data.find(name); jt != raw.cell_data.end()) {
      f = &jt->second;
      cell = true;
    }
    if (!f) fail("no field \"" + name + "\" (" + fieldList() + ")");
    const std::size_t count = cell ? nc : nn;
    const int nk = f->components;
    if (nk < 1 || f->values.size() != count * std::size_t(nk))
      fail("field \"" + name + "\": " + std::to_string(f->values.size()) + " values for " + std::to_string(count) +
           (cell ? " cells" : " nodes") + " x " + std::to_string(nk) + " components");
    if (want_components == 1 && nk != 1)
      fail("field \"" + name + "\" has " + std::to_string(nk) + " components, expected a scalar");
    if (want_components == 3 && nk != 2 && nk != 3)
      fail("field \"" + name + "\" has " + std::to_string(nk) +
           " component(s), expected a vector (2 or 3) or three scalar fields");
    for (std::size_t i = 0; i < count; ++i)
      for (int k = 0; k < nk; ++k)
        if (!std::isfinite(f->values[i * nk + k])) {
          std::ostringstream os;
          os << "field \"" << name << "\" is not finite at " << (cell ? cellName(i) : "node " + std::to_string(i))
             << " (component " << k << ": " << f->values[i * nk + k] << ")";
          fail(os.str());
        }
    out.assign(nn, 0.0);
    if (component >= nk) return nk;  // a 2-component vector's z
    if (!cell) {
      for (std::size_t n = 0; n < nn; ++n) out[n] = f->values[n * nk + component];
      return nk;
    }
    // Volume-weighted average of the cells around each node (see buildMesh's comment).
    const std::vector<double>& V = volumes();
    std::vector<double> wsum(nn, 0.0);
    for (std::size_t c = 0; c < nc; ++c) {
      const double val = f->values[c * nk + component];
      for (std::int32_t i = m.offset_[c]; i < m.offset_[c + 1]; ++i) {
        out[m.conn_[i]] += V[c] * val;
        wsum[m.conn_[i]] += V[c];
      }
    }
    for (std::size_t n = 0; n < nn; ++n)
      if (wsum[n] > 0) out[n] /= wsum[n];
    return nk;
  };

  m.u_.assign(nn, 0.0);
  m.v_.assign(nn, 0.0);
  m.w_.assign(nn, 0.0);
  if (opt.velocity.size() == 1) {
    nodeValues(opt.velocity[0], 3, 0, m.u_);
    nodeValues(opt.velocity[0], 3, 1, m.v_);
    nodeValues(opt.velocity[0], 3, 2, m.w_);
  } else if (opt.velocity.size() == 3) {
    nodeValues(opt.velocity[0], 1, 0, m.u_);
    nodeValues(opt.velocity[1], 1, 0, m.v_);
    nodeValues(opt.velocity[2], 1, 0, m.w_);
  } else if (!opt.velocity.empty()) {
    fail("velocity: give one vector field name or three scalar field names (got " +
         std::to_string(opt.velocity.size()) + ")");
  }
  for (std::size_t n = 0; n < nn; ++n) {
    const double q[3] = {opt.velocity_scale * m.u_[n], opt.velocity_scale * m.v_[n], opt.velocity_scale * m.w_[n]};
    m.u_[n] = R[0][0] * q[0] + R[0][1] * q[1] + R[0][2] * q[2];
    m.v_[n] = R[1][0] * q[0] + R[1][1] * q[1] + R[1][2] * q[2];
    m.w_[n] = R[2][0] * q[0] + R[2][1] * q[1] + R[2][2] * q[2];
  }
  // A node speed far beyond the typical one (a unit mix-up, a diverged solution, a stray cell value)
  // is probably wrong but may be real (a jet): a warning, not an error, naming the fastest node.
  if (!opt.velocity.empty() && opt.warn_fast_nodes) {
    std::vector<double> speed;
    speed.reserve(nn);
    std::size_t fastest = 0;
    double vmax = -1;
    for (std::size_t n = 0; n < nn; ++n) {
      if (cells_of_node_count[n] == 0) continue;
      const double sp = std::sqrt(m.u_[n] * m.u_[n] + m.v_[n] * m.v_[n] + m.w_[n] * m.w_[n]);
      speed.push_back(sp);
      if (sp > vmax) vmax = sp, fastest = n;
    }
    if (!speed.empty()) {
      auto mid = speed.begin() + std::ptrdiff_t(speed.size() / 2);
      std::nth_element(speed.begin(), mid, speed.end());
      const double median = *mid;
      if (median > 0 && vmax > kFastNodeFactor * median) {
        const auto over = std::count_if(speed.begin(), speed.end(), [&](double v) { return v > kFastNodeFactor * median; });
        std::ostringstream os;
        os.precision(6);
        os << src << ": " << over << " node" << (over > 1 ? "s" : "") << " faster than " << kFastNodeFactor
           << " x the median node speed " << median << " m/s, up to " << vmax << " m/s at node " << fastest
           << " (" << m.x_[fastest] << ", " << m.y_[fastest] << ", " << m.z_[fastest]
           << ") m: check the velocity field and velocity_unit";
        m.warnings_.push_back(os.str());
      }
    }
  }
  if (!opt.density.empty()) {
    if (!(opt.density_scale > 0)) fail("density scale must be > 0");
    nodeValues(opt.density, 1, 0, m.rho_);
    for (std::size_t n = 0; n < nn; ++n) {
      if (cells_of_node_count[n] > 0 && !(m.rho_[n] > 0))
        fail("field \"" + opt.density + "\" (density) must be > 0, got " + std::to_string(m.rho_[n]) + " at node " +
             std::to_string(n));
      m.rho_[n] *= opt.density_scale;
    }
  }

  // ---- locality: cells along a Morton curve, nodes in order of first use ------------------------
  // A query touches one cell's connectivity and its nodes' coordinates and velocities; with cells
  // that are close in space also close in memory (and their nodes with them) a fragment's cells
  // share cache lines with its neighbours'. Boundary sets below are mapped through node_new.
  std::vector<std::int32_t> node_new;  // old node id -> new (identity when not reordered)
  if (opt.reorder && nc > 1) {
    // (key, cell) pairs: sorting them is the stable sort by key, on all threads
    std::vector<std::pair<std::uint64_t, std::int32_t>> order(nc);
    double span[3];
    detail::boxSpan(m.lo_.data(), m.hi_.data(), span);
#pragma omp parallel for schedule(static)
    for (std::int64_t ci = 0; ci < std::int64_t(nc); ++ci) {
      const Vec3 g = m.cellCentroid(std::int32_t(ci));
      const std::uint64_t code = detail::mortonCode(g.data(), m.lo_.data(), span, dim);
      order[std::size_t(ci)] = {code, std::int32_t(ci)};
    }
    __gnu_parallel::sort(order.begin(), order.end());
    std::vector<CellType> type(nc);
    std::vector<std::int32_t> off(nc + 1), conn(m.conn_.size());
    std::vector<std::int64_t> ids(nc);
    node_new.assign(nn, -1);
    std::int32_t next = 0;
    off[0] = 0;
    for (std::size_t c = 0; c < nc; ++c) {
      const std::int32_t o = order[c].second;
      type[c] = m.type_[o];
      ids[c] = raw.cell_ids.empty() ? std::int64_t(o) : raw.cell_ids[o];
      std::int32_t k = off[c];
      for (std::int32_t i = m.offset_[o]; i < m.offset_[o + 1]; ++i) {
        std::int32_t& nw = node_new[m.conn_[i]];
        if (nw < 0) nw = next++;
        conn[k++] = nw;
      }
      off[c + 1] = k;
    }
    for (std::size_t n = 0; n < nn; ++n)
      if (node_new[n] < 0) node_new[n] = next++;  // isolated nodes last
    for (auto* v : {&m.x_, &m.y_, &m.z_, &m.u_, &m.v_, &m.w_, &m.rho_}) {
      if (v->empty()) continue;
      std::vector<double> w(nn);
      for (std::size_t n = 0; n < nn; ++n) w[node_new[n]] = (*v)[n];
      v->swap(w);
    }
    m.type_.swap(type);
    m.offset_.swap(off);
    m.conn_.swap(conn);
    m.file_cell_id_.swap(ids);
  }
  auto newNode = [&](std::int64_t id) { return node_new.empty() ? std::int32_t(id) : node_new[std::size_t(id)]; };

  // ---- face adjacency ------------------------------------------------------------------------------
  m.nbr_.assign(nc * UnstructuredMesh::kFaceSlots, kUnusedSlot);
  std::vector<FaceEntry> hull;  // the faces of one cell only, sorted by key
  {
    // Every cell's faces with their keys (sorted node ids), in cell order...
    std::vector<std::size_t> first_face(nc + 1, 0);
    for (std::size_t c = 0; c < nc; ++c) first_face[c + 1] = first_face[c] + std::size_t(elements::faces(m.type_[c]).count);
    const std::size_t nf = first_face[nc];
    if (nf >= std::size_t(std::numeric_limits<std::uint32_t>::max())) fail("more than 2^32 - 1 cell faces");
    // (not zero-filled: every entry is written, each page first by the thread that fills it)
    const std::unique_ptr<FaceEntry[]> face(new FaceEntry[nf]);
#pragma omp parallel for schedule(static)
    for (std::int64_t ci = 0; ci < std::int64_t(nc); ++ci) {
      const std::int32_t c = std::int32_t(ci);
      std::int32_t fn[4];
      for (int f = 0; f < elements::faces(m.type_[std::size_t(c)]).count; ++f) {
        FaceEntry& e = face[first_face[std::size_t(c)] + std::size_t(f)];
        makeKey(fn, m.faceNodes(c, f, fn), e.key);
        e.cell = c;
        e.local = f;
      }
    }
    // ... bucketed by their smallest node (a counting sort: equal faces share a bucket, of about
    // twenty faces), each bucket then sorted by (key, cell, local face) and matched on all
    // threads. (One sort of all the faces was 40% of loading a 1.4M-cell mesh.) Which cells
    // share a face, the hull and any message do not depend on the thread count.
    std::vector<std::size_t> bucket(nn + 1, 0);
    for (std::size_t i = 0; i < nf; ++i) ++bucket[std::size_t(face[i].key[0]) + 1];
    for (std::size_t n = 0; n < nn; ++n) bucket[n + 1] += bucket[n];
    const std::unique_ptr<std::uint32_t[]> in_bucket(new std::uint32_t[nf]);
    {
      std::vector<std::size_t> fill(bucket.begin(), bucket.end() - 1);
      for (std::size_t i = 0; i < nf; ++i) in_bucket[fill[std::size_t(face[i].key[0])]++] = std::uint32_t(i);
    }
    const auto faceLess = [](const FaceEntry& x, const FaceEntry& y) {
      if (keyLess(x, y)) return true;
      if (keyLess(y, x)) return false;
      return x.cell != y.cell ? x.cell < y.cell : x.local < y.local;
    };
    std::vector<FaceEntry> shared_too_often;  // the first (lowest-key) face of more than two cells, and its cells
#pragma omp parallel
    {
      std::vector<FaceEntry> local_hull, local_bad, group;
#pragma omp for schedule(dynamic, 1024) nowait
      for (std::int64_t ni = 0; ni < std::int64_t(nn); ++ni) {
        const std::size_t b0 = bucket[std::size_t(ni)], b1 = bucket[std::size_t(ni) + 1];
        if (b0 == b1) continue;
        group.clear();
        for (std::size_t k = b0; k < b1; ++k) group.push_back(face[in_bucket[k]]);
        std::sort(group.begin(), group.end(), faceLess);
        for (std::size_t i = 0; i < group.size();) {
          std::size_t j = i + 1;
          while (j < group.size() && keyEqual(group[i], group[j])) ++j;
          if (j - i == 1) {
            local_hull.push_back(group[i]);
          } else if (j - i == 2) {
            m.nbr_[std::size_t(group[i].cell) * UnstructuredMesh::kFaceSlots + group[i].local] = group[i + 1].cell;
            m.nbr_[std::size_t(group[i + 1].cell) * UnstructuredMesh::kFaceSlots + group[i + 1].local] = group[i].cell;
          } else if (local_bad.empty() || keyLess(group[i], local_bad.front())) {
            local_bad.assign(group.begin() + std::ptrdiff_t(i), group.begin() + std::ptrdiff_t(j));
          }
          i = j;
        }
      }
#pragma omp critical(icetraj_mesh_faces)
      {
        hull.insert(hull.end(), local_hull.begin(), local_hull.end());
        if (!local_bad.empty() && (shared_too_often.empty() || keyLess(local_bad.front(), shared_too_often.front())))
          shared_too_often.swap(local_bad);
      }
    }
    if (!shared_too_often.empty()) {
      // named as in the file (both were renumbered above): the cells by their file ids, the
      // nodes by their indices there, each in increasing order
      const std::vector<FaceEntry>& g = shared_too_often;
      std::vector<std::pair<std::int64_t, CellType>> named;
      for (const FaceEntry& e : g) named.push_back({m.fileCellId(e.cell), m.type_[std::size_t(e.cell)]});
      std::sort(named.begin(), named.end());
      std::string cells;
      for (std::size_t k = 0; k < named.size(); ++k)
        cells += (k > 0 ? ", " : "") + std::string("cell ") + std::to_string(named[k].first) + " (" +
                 toString(named[k].second) + ")";
      std::vector<std::int32_t> file_node(nn);
      for (std::size_t n = 0; n < nn; ++n) file_node[node_new.empty() ? n : std::size_t(node_new[n])] = std::int32_t(n);
      std::vector<std::int32_t> face_nodes;
      for (int k = 0; k < 4 && g[0].key[k] != std::numeric_limits<std::int32_t>::max(); ++k)
        face_nodes.push_back(file_node[std::size_t(g[0].key[k])]);
      std::sort(face_nodes.begin(), face_nodes.end());
      std::string nodes;
      for (std::size_t k = 0; k < face_nodes.size(); ++k) nodes += (k ? " " : "") + std::to_string(face_nodes[k]);
      fail("the face with nodes " + nodes + " is shared by " + std::to_string(g.size()) + " cells (" + cells +
           "): the mesh is not a manifold");
    }
    // (hull faces have distinct keys: sorted by key, whatever order the threads appended them in)
    std::sort(hull.begin(), hull.end(), [](const FaceEntry& x, const FaceEntry& y) { return keyLess(x, y); });
  }

  // ---- boundary names ------------------------------------------------------------------------------
  std::vector<std::int32_t> hull_tag(hull.size(), -1);
  {
    std::int32_t fn[4];
    std::int64_t off_hull = 0, twice = 0;
    std::string off_hull_set, twice_set;
    for (const BoundarySet& bs : raw.boundaries) {
      int b = m.findBoundary(bs.name);
      if (b < 0) {
        b = m.boundaryCount();
        m.boundary_names_.push_back(bs.name);
      }
      const std::size_t nf = bs.types.size();
      if (bs.offsets.size() != nf + 1 || bs.offsets.front() != 0 ||
          bs.offsets.back() != std::int64_t(bs.connectivity.size()))
        fail("boundary \"" + bs.name + "\": offsets do not match its " + std::to_string(nf) + " faces");
      for (std::size_t f = 0; f < nf; ++f) {
        const CellType ft = bs.types[f];
        const bool ok = dim == 2 ? ft == CellType::Line : (ft == CellType::Triangle || ft == CellType::Quad);
        const std::int64_t a = bs.offsets[f], e = bs.offsets[f + 1];
        if (!ok || e - a != nodeCount(ft))
          fail("boundary \"" + bs.name + "\" face " + std::to_string(f) + ": a " + toString(ft) + " with " +
               std::to_string(e - a) + " nodes cannot bound a " + std::to_string(dim) + "D mesh");
        for (std::int64_t i = a; i < e; ++i) {
          if (bs.connectivity[i] < 0 || bs.connectivity[i] >= std::int64_t(nn))
            fail("boundary \"" + bs.name + "\" face " + std::to_string(f) + " references node " +
                 std::to_string(bs.connectivity[i]) + ", out of range [0, " + std::to_string(nn) + ")");
          fn[i - a] = newNode(bs.connectivity[i]);
        }
        FaceEntry key;
        makeKey(fn, int(e - a), key.key);
        auto it = std::lower_bound(hull.begin(), hull.end(), key, [](const FaceEntry& x, const FaceEntry& y) { return keyLess(x, y); });
        if (it == hull.end() || !keyEqual(*it, key)) {
          if (off_hull++ == 0) off_hull_set = bs.name;
          continue;
        }
        std::int32_t& tag = hull_tag[std::size_t(it - hull.begin())];
        if (tag >= 0 && tag != b) {
          if (twice++ == 0) twice_set = bs.name;
          continue;
        }
        tag = b;
      }
    }
    if (off_hull)
      m.warnings_.push_back(src + ": " + std::to_string(off_hull) + " boundary face(s) (first in \"" + off_hull_set +
                            "\") are not on the mesh hull; ignored");
    if (twice)
      m.warnings_.push_back(src + ": " + std::to_string(twice) + " boundary face(s) (first in \"" + twice_set +
                            "\") already belong to another boundary; the first one is kept");
  }
  {
    int unnamed = -1;
    for (std::size_t i = 0; i < hull.size(); ++i) {
      std::int32_t b = hull_tag[i];
      if (b < 0) {
        if (unnamed < 0) {
          unnamed = m.findBoundary("boundary");
          if (unnamed < 0) {
            unnamed = m.boundaryCount();
            m.boundary_names_.push_back("boundary");
          }
        }
        b = unnamed;
      }
      m.nbr_[std::size_t(hull[i].cell) * UnstructuredMesh::kFaceSlots + hull[i].local] = -1 - b;
    }
  }
  m.boundary_faces_.assign(std::size_t(m.boundaryCount()), 0);
  for (std::size_t c = 0; c < nc; ++c) {
    const int fc = elements::faces(m.type_[c]).count;
    for (int f = 0; f < fc; ++f) {
      const std::int32_t nb = m.nbr_[c * UnstructuredMesh::kFaceSlots + f];
      if (nb < 0) ++m.boundary_faces_[std::size_t(-1 - nb)];
    }
  }

  // ---- walls ---------------------------------------------------------------------------------------
  m.boundary_wall_.assign(std::size_t(m.boundaryCount()), 0);
  if (!opt.walls.empty()) {
    for (const std::string& w : opt.walls) {
      const int b = m.findBoundary(w);
      if (b < 0) fail("walls: no boundary named \"" + w + "\" (boundaries: " + join(m.boundary_names_) + ")");
      m.boundary_wall_[std::size_t(b)] = 1;
    }
  } else {
    bool any_wall_name = false;
    for (const std::string& n : m.boundary_names_)
      any_wall_name = any_wall_name || lower(n).find("wall") != std::string::npos;
    static const char* const kOpen[] = {"farfield", "far_field", "far-field",  "inlet",    "outlet",
                                        "inflow",   "outflow",   "freestream", "symmetry", "periodic"};
    for (int b = 0; b < m.boundaryCount(); ++b) {
      const std::string n = lower(m.boundary_names_[std::size_t(b)]);
      bool wall;
      if (any_wall_name) {
        wall = n.find("wall") != std::string::npos;
      } else {
        wall = m.boundary_names_[std::size_t(b)] != "boundary";
        for (const char* o : kOpen) wall = wall && n.find(o) == std::string::npos;
      }
      m.boundary_wall_[std::size_t(b)] = wall ? 1 : 0;
    }
  }
  // ---- the copies for point location ------------------------------------------------------------
  constexpr int kRec = UnstructuredMesh::kRecord;
  m.rec_.assign(kRec * m.x_.size(), 0.0);
  for (std::size_t n = 0; n < m.x_.size(); ++n) {
    double* r = &m.rec_[kRec * n];
    r[0] = m.x_[n], r[1] = m.y_[n], r[2] = m.z_[n];
    r[3] = m.u_[n], r[4] = m.v_[n], r[5] = m.w_[n];
    r[6] = m.rho_.empty() ? 0.0 : m.rho_[n];
  }
  constexpr int kSlots = UnstructuredMesh::kMaxCellNodes;
  m.slots_.resize(kSlots * nc);
  for (std::size_t c = 0; c < nc; ++c) {
    const std::int32_t* nd = m.cellNodes(std::int32_t(c));
    const int k = m.cellNodeCount(std::int32_t(c));
    for (int i = 0; i < kSlots; ++i) m.slots_[kSlots * c + i] = nd[i < k ? i : 0];
  }
  return m;
}

}  // namespace icetraj::mesh
