// buildMesh(): a RawMesh checked and converted, phase by phase (mesh/detail/mesh_build.hpp lists
// them). This file: the checks, the nodes, the orientation, the fields, the locality reordering and
// the copies for point location; mesh_build_faces.cpp: face adjacency, boundaries, walls.
#include <algorithm>
#include <parallel/algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "kernel/error.hpp"
#include "mesh/detail/mesh_build.hpp"
#include "mesh/detail/morton.hpp"
#include "mesh/elements.hpp"

namespace icetraj::mesh {

namespace {

constexpr double kPi = 3.14159265358979323846;
// A corner Jacobian within this fraction of (cell diagonal)^dim of zero counts as zero volume.
// Aspect ratios up to ~1e6 in one direction (boundary-layer cells) stay well above it.
constexpr double kZeroVolumeRel = 1e-13;
// Node speeds above this multiple of the median node speed are warned about.
constexpr double kFastNodeFactor = 5.0;
// CellType values are below this (the orientation counts are indexed by type).
constexpr int kTypes = 15;

/// R = Rz(deg[0]) Ry(deg[1]) Rx(deg[2]) (MeshTransform::rotate_deg).
void rotation(const Vec3& deg, double R[3][3]) {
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

// A cell's orientation verdict (checkOrientation), with the local node it was found at.
enum : std::int8_t { kPositive = 0, kNegative = 1, kZero = 2, kTwisted = 3 };

/// The verdict on one cell's corner and centre Jacobians, and where the first zero (kZero) or
/// negative (kTwisted) one is (k: the centre).
std::int8_t orientationOf(CellType t, const double (*X)[3], int dim, std::int8_t& at) {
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
    at = std::int8_t(at_zero);
    return kZero;
  }
  if (npos > 0 && nneg > 0) {
    at = std::int8_t(at_neg);
    return kTwisted;
  }
  at = -1;
  return nneg > 0 ? kNegative : kPositive;
}

}  // namespace

namespace detail {

MeshBuild::MeshBuild(const RawMesh& r, const MeshOptions& o)
    : raw(r), opt(o), src(r.source.empty() ? std::string("mesh") : r.source) {}

void MeshBuild::fail(const std::string& msg) const { throw InputError(src + ": " + msg); }

std::string MeshBuild::cellName(std::size_t c) const {
  std::ostringstream os;
  os << "cell " << (raw.cell_ids.size() == raw.types.size() ? raw.cell_ids[c] : std::int64_t(c)) << " ("
     << toString(raw.types[c]) << ")";
  return os.str();
}

// ---- sizes and cells ---------------------------------------------------------------------------

void MeshBuild::checkSizes() const {
  if (raw.points.size() % 3 != 0) fail("points: " + std::to_string(raw.points.size()) + " values, not x, y, z triples");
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
}

// Cell types, one dimension, node counts, node indices in range and not repeated.
void MeshBuild::checkCells() {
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
}

void MeshBuild::copyTopology() {
  m.source_ = src;
  m.dim_ = dim;
  m.type_ = raw.types;
  m.offset_.resize(nc + 1);
  for (std::size_t c = 0; c <= nc; ++c) m.offset_[c] = static_cast<std::int32_t>(raw.offsets[c]);
  m.conn_.resize(raw.connectivity.size());
  for (std::size_t i = 0; i < raw.connectivity.size(); ++i) m.conn_[i] = static_cast<std::int32_t>(raw.connectivity[i]);
  m.file_cell_id_ = raw.cell_ids;
}

// ---- nodes: finite, transformed ------------------------------------------------------------------

void MeshBuild::transformNodes() {
  const MeshTransform& tf = opt.transform;
  if (dim == 2 && (tf.rotate_deg[1] != 0 || tf.rotate_deg[2] != 0))
    fail("transform.rotate_deg: a 2D mesh can only be rotated about z (got [" + std::to_string(tf.rotate_deg[0]) +
         ", " + std::to_string(tf.rotate_deg[1]) + ", " + std::to_string(tf.rotate_deg[2]) + "])");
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
}

// ---- cell validity: corner (and centre) Jacobians ----------------------------------------------------

void MeshBuild::checkOrientation() {
  std::vector<std::int8_t> verdict(nc), at(nc);
  orientationVerdicts(verdict, at);
  reorientMirroredTypes(verdict, at);
}

// The Jacobians in parallel (a third of loading a 1.4M-cell mesh on one thread); the verdicts are
// read in cell order after, so that the first bad cell is the one reported whatever the threads.
void MeshBuild::orientationVerdicts(std::vector<std::int8_t>& verdict, std::vector<std::int8_t>& at) const {
#pragma omp parallel for schedule(static)
  for (std::int64_t ci = 0; ci < std::int64_t(nc); ++ci) {
    const std::size_t c = std::size_t(ci);
    double X[elements::kMaxNodes][3];
    m.gatherNodes(static_cast<std::int32_t>(c), X);
    verdict[c] = orientationOf(m.type_[c], X, dim, at[c]);
  }
}

// A zero-volume or twisted cell is an error; so is a type with both orientations. A type whose
// cells are all negative uses the mirrored node order: reordered, with a warning.
void MeshBuild::reorientMirroredTypes(const std::vector<std::int8_t>& verdict, const std::vector<std::int8_t>& at) {
  std::int64_t pos[kTypes] = {}, neg[kTypes] = {};
  std::int64_t first_neg[kTypes];
  std::fill(first_neg, first_neg + kTypes, -1);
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
    const int ti = int(t);
    if (verdict[c] == kNegative) {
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

// ---- isolated nodes, bounds ----------------------------------------------------------------------

void MeshBuild::countNodeUses() {
  cells_of_node.assign(nn, 0);
  for (std::int32_t id : m.conn_) ++cells_of_node[id];
  std::size_t isolated = 0, first = 0;
  for (std::size_t n = 0; n < nn; ++n)
    if (cells_of_node[n] == 0) first = isolated++ ? first : n;
  if (isolated)
    m.warnings_.push_back(src + ": " + std::to_string(isolated) + " isolated node" + (isolated > 1 ? "s" : "") +
                          " (in no cell), e.g. node " + std::to_string(first) + "; ignored");
  m.lo_ = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           std::numeric_limits<double>::infinity()};
  m.hi_ = {-m.lo_[0], -m.lo_[1], -m.lo_[2]};
  for (std::size_t n = 0; n < nn; ++n) {
    if (cells_of_node[n] == 0) continue;
    const double p[3] = {m.x_[n], m.y_[n], m.z_[n]};
    for (int a = 0; a < 3; ++a) m.lo_[a] = std::min(m.lo_[a], p[a]), m.hi_[a] = std::max(m.hi_[a], p[a]);
  }
}

// ---- fields ----------------------------------------------------------------------------------------

std::string MeshBuild::fieldList() const {
  std::vector<std::string> pn, cn;
  for (const auto& kv : raw.point_data) pn.push_back(kv.first);
  for (const auto& kv : raw.cell_data) cn.push_back(kv.first);
  return "node fields: " + joinNames(pn) + "; cell fields: " + joinNames(cn);
}

// The field named `name` as MeshOptions::data chooses it: Auto and Point take the node data when
// the file has both, Cell the cell data; Point and Cell refuse a field that is only the other kind.
const Field& MeshBuild::chooseField(const std::string& name, bool& cell) const {
  const auto pt = raw.point_data.find(name);
  const auto ct = raw.cell_data.find(name);
  const bool has_point = pt != raw.point_data.end(), has_cell = ct != raw.cell_data.end();
  if (!has_point && !has_cell) fail("no field \"" + name + "\" (" + fieldList() + ")");
  if (opt.data == FieldSource::Point && !has_point)
    fail("field \"" + name + "\" is cell data only, but node (point) data was asked for (" + fieldList() + ")");
  if (opt.data == FieldSource::Cell && !has_cell)
    fail("field \"" + name + "\" is node (point) data only, but cell data was asked for (" + fieldList() + ")");
  cell = opt.data == FieldSource::Cell || !has_point;
  return cell ? ct->second : pt->second;
}

void MeshBuild::checkField(const std::string& name, const Field& f, bool cell, int want_components) const {
  const std::size_t count = cell ? nc : nn;
  const int nk = f.components;
  if (nk < 1 || f.values.size() != count * std::size_t(nk))
    fail("field \"" + name + "\": " + std::to_string(f.values.size()) + " values for " + std::to_string(count) +
         (cell ? " cells" : " nodes") + " x " + std::to_string(nk) + " components");
  if (want_components == 1 && nk != 1)
    fail("field \"" + name + "\" has " + std::to_string(nk) + " components, expected a scalar");
  if (want_components == 3 && nk != 2 && nk != 3)
    fail("field \"" + name + "\" has " + std::to_string(nk) +
         " component(s), expected a vector (2 or 3) or three scalar fields");
  for (std::size_t i = 0; i < count; ++i)
    for (int k = 0; k < nk; ++k)
      if (!std::isfinite(f.values[i * nk + k])) {
        std::ostringstream os;
        os << "field \"" << name << "\" is not finite at " << (cell ? cellName(i) : "node " + std::to_string(i))
           << " (component " << k << ": " << f.values[i * nk + k] << ")";
        fail(os.str());
      }
}

const std::vector<double>& MeshBuild::volumes() {
  if (volume.empty()) {
    volume.resize(nc);
    for (std::size_t c = 0; c < nc; ++c) volume[c] = m.cellVolume(std::int32_t(c));
  }
  return volume;
}

// Volume-weighted average of the cells around each node (see buildMesh's comment in mesh.hpp).
void MeshBuild::averageToNodes(const Field& f, int component, std::vector<double>& out) {
  const int nk = f.components;
  const std::vector<double>& V = volumes();
  std::vector<double> wsum(nn, 0.0);
  for (std::size_t c = 0; c < nc; ++c) {
    const double val = f.values[c * nk + component];
    for (std::int32_t i = m.offset_[c]; i < m.offset_[c + 1]; ++i) {
      out[m.conn_[i]] += V[c] * val;
      wsum[m.conn_[i]] += V[c];
    }
  }
  for (std::size_t n = 0; n < nn; ++n)
    if (wsum[n] > 0) out[n] /= wsum[n];
}

// One component of a node or cell field as node values; returns the field's component count.
int MeshBuild::nodeValues(const std::string& name, int want_components, int component, std::vector<double>& out) {
  bool cell = false;
  const Field& f = chooseField(name, cell);
  checkField(name, f, cell, want_components);
  const int nk = f.components;
  out.assign(nn, 0.0);
  if (component >= nk) return nk;  // a 2-component vector's z
  if (!cell) {
    for (std::size_t n = 0; n < nn; ++n) out[n] = f.values[n * nk + component];
    return nk;
  }
  if (averaged.insert(name).second)
    m.warnings_.push_back(src + ": field \"" + name +
                          "\" is cell data: averaged to the nodes (volume-weighted average of the cells around "
                          "each node)");
  averageToNodes(f, component, out);
  return nk;
}

void MeshBuild::readVelocity() {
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
}

// A node speed far beyond the typical one (a unit mix-up, a diverged solution, a stray cell value)
// is probably wrong but may be real (a jet): a warning, not an error, naming the fastest node.
void MeshBuild::warnFastNodes() {
  if (opt.velocity.empty() || !opt.warn_fast_nodes) return;
  std::vector<double> speed;
  speed.reserve(nn);
  std::size_t fastest = 0;
  double vmax = -1;
  for (std::size_t n = 0; n < nn; ++n) {
    if (cells_of_node[n] == 0) continue;
    const double sp = std::sqrt(m.u_[n] * m.u_[n] + m.v_[n] * m.v_[n] + m.w_[n] * m.w_[n]);
    speed.push_back(sp);
    if (sp > vmax) vmax = sp, fastest = n;
  }
  if (speed.empty()) return;
  auto mid = speed.begin() + std::ptrdiff_t(speed.size() / 2);
  std::nth_element(speed.begin(), mid, speed.end());
  const double median = *mid;
  if (!(median > 0 && vmax > kFastNodeFactor * median)) return;
  const auto over = std::count_if(speed.begin(), speed.end(), [&](double v) { return v > kFastNodeFactor * median; });
  std::ostringstream os;
  os.precision(6);
  os << src << ": " << over << " node" << (over > 1 ? "s" : "") << " faster than " << kFastNodeFactor
     << " x the median node speed " << median << " m/s, up to " << vmax << " m/s at node " << fastest << " ("
     << m.x_[fastest] << ", " << m.y_[fastest] << ", " << m.z_[fastest]
     << ") m: check the velocity field and velocity_unit";
  m.warnings_.push_back(os.str());
}

void MeshBuild::readDensity() {
  if (opt.density.empty()) return;
  if (!(opt.density_scale > 0)) fail("density scale must be > 0");
  nodeValues(opt.density, 1, 0, m.rho_);
  for (std::size_t n = 0; n < nn; ++n) {
    if (cells_of_node[n] > 0 && !(m.rho_[n] > 0))
      fail("field \"" + opt.density + "\" (density) must be > 0, got " + std::to_string(m.rho_[n]) + " at node " +
           std::to_string(n));
    m.rho_[n] *= opt.density_scale;
  }
}

// ---- locality: cells along a Morton curve, nodes in order of first use -----------------------------

// A query touches one cell's connectivity and its nodes' coordinates and velocities; with cells
// that are close in space also close in memory (and their nodes with them) a fragment's cells
// share cache lines with its neighbours'. Boundary sets are mapped through node_new after this.
void MeshBuild::reorderForLocality() {
  if (!opt.reorder || nc <= 1) return;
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

// ---- the copies for point location ---------------------------------------------------------------

void MeshBuild::makeLocationCopies() {
  m.node_of_file_ = node_new;  // (a new solution in the file's node order: setNodeVelocity)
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
}

}  // namespace detail

// ---- buildMesh ---------------------------------------------------------------------------------------

UnstructuredMesh buildMesh(const RawMesh& raw, const MeshOptions& opt) {
  detail::MeshBuild b(raw, opt);
  b.nn = raw.points.size() / 3;
  b.nc = raw.types.size();
  b.checkSizes();
  b.checkCells();
  b.copyTopology();
  b.transformNodes();
  b.checkOrientation();
  b.countNodeUses();
  b.readVelocity();
  b.warnFastNodes();
  b.readDensity();
  b.reorderForLocality();
  b.matchFaces();
  b.nameHullFaces();
  b.markWalls();
  b.makeLocationCopies();
  return std::move(b.m);
}

}  // namespace icetraj::mesh
