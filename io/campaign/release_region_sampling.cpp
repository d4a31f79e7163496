#include "io/campaign/release_region_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>

#include "io/common/number_text.hpp"
#include "kernel/error.hpp"
#include "kernel/rotation.hpp"
#include "kernel/vec3.hpp"
#include "mesh/mesh.hpp"

namespace icetraj::io {

using kernel::add;
using kernel::cross;
using kernel::dot;
using kernel::norm;
using kernel::scale;
using kernel::sub;
using kernel::unit;

namespace {

constexpr Vec3 kX{1, 0, 0}, kY{0, 1, 0}, kZ{0, 0, 1};

/// The unit part of a perpendicular to n (n unit): zero when a is along n.
Vec3 perpendicularPart(const Vec3& a, const Vec3& n) {
  const Vec3 p = sub(a, scale(n, dot(a, n)));
  const double l = norm(p);
  return l > 1e-9 * std::max(1.0, norm(a)) ? scale(p, 1.0 / l) : Vec3{0, 0, 0};
}

/// The tangent of a surface of normal n: the airplane x axis projected on it (streamwise, for a
/// wing), or y where the surface faces along x.
Vec3 surfaceTangent(const Vec3& n) {
  const Vec3 t = perpendicularPart(kX, n);
  return norm(t) > 0.1 ? t : perpendicularPart(kY, n);
}


/// A hull face of one boundary: its cell, local face and the file's cell id (the face id order).
struct HullFaceRef {
  std::int64_t file_cell;
  int face;
  std::int32_t cell;
};

std::vector<HullFaceRef> boundaryFaces(const mesh::UnstructuredMesh& m, int b) {
  std::vector<HullFaceRef> faces;
  for (std::int32_t c = 0; c < m.cellCount(); ++c)
    for (int f = 0; f < m.faceCount(c); ++f) {
      const std::int32_t nb = m.neighbour(c, f);
      if (mesh::UnstructuredMesh::isBoundary(nb) && mesh::UnstructuredMesh::boundaryIndex(nb) == b)
        faces.push_back({m.fileCellId(c), f, c});
    }
  std::sort(faces.begin(), faces.end(),
            [](const HullFaceRef& x, const HullFaceRef& y) { return std::tie(x.file_cell, x.face) < std::tie(y.file_cell, y.face); });
  return faces;
}

bool inBox(const Vec3& p, const std::array<Vec3, 2>& box) {
  for (int i = 0; i < 3; ++i)
    if (p[i] < box[0][i] || p[i] > box[1][i]) return false;
  return true;
}

}  // namespace

void RegionSampler::addPiece(const Piece& p, double measure) {
  if (!(measure > 0)) return;  // a degenerate face or a repeated polyline point draws nothing
  total_ += measure;
  pieces_.push_back(p);
  end_.push_back(total_);
}

RegionSampler::RegionSampler(const ReleaseRegion& r, bool planar, const std::string& where) : r_(r) {
  ICETRAJ_CHECK(r.kind != RegionKind::Boundary, "RegionSampler: a boundary region needs the mesh");
  if (r.kind == RegionKind::Rectangle) {
    const Vec3 n = unit(cross(r.u, r.v));
    // Two triangles of equal area cover the rectangle; at() maps the square directly instead.
    addPiece({r.center, r.u, r.v, n, -1, true}, 4 * norm(cross(r.u, r.v)));
    return;
  }
  if (r.kind == RegionKind::Disk) {
    addPiece({r.center, {0, 0, 0}, {0, 0, 0}, unit(*r.normal), -1, true}, std::numbers::pi * r.radius * r.radius);
    return;
  }
  for (std::size_t k = 1; k < r.points.size(); ++k) {
    const Vec3 d = sub(r.points[k], r.points[k - 1]);
    const double l = norm(d);
    if (!(l > 0)) continue;
    const Vec3 t = scale(d, 1.0 / l);
    Vec3 n{0, 0, 0};
    if (r.normal) {
      n = perpendicularPart(*r.normal, t);
      if (norm(n) == 0)
        throw InputError("release.region.normal: " + messageVector(*r.normal) + " lies along piece " + std::to_string(k) +
                         " of the region, which then has no side to stand off to (" + where + ")");
    } else if (planar) {
      n = cross(kZ, t);  // the left side of A -> B in the x-y plane
    }
    addPiece({r.points[k - 1], r.points[k], {0, 0, 0}, n, -1, false}, l);
  }
}

RegionSampler::RegionSampler(const ReleaseRegion& r, const mesh::UnstructuredMesh& m, const std::string& case_file)
    : r_(r) {
  const int b = m.findBoundary(r.boundary);
  if (b < 0) {
    std::string names;
    for (int k = 0; k < m.boundaryCount(); ++k) names += (k ? ", " : "") + m.boundaryName(k);
    throw InputError("release.region.boundary: the mesh " + m.source() + " has no boundary \"" + r.boundary +
                     "\" (it has: " + names + ") (" + SourceLoc{case_file, r.boundary_line, 0}.str() + ")");
  }
  const std::vector<HullFaceRef> faces = boundaryFaces(m, b);
  Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (std::size_t id = 0; id < faces.size(); ++id) {
    std::int32_t nodes[4];
    const int k = m.faceNodes(faces[id].cell, faces[id].face, nodes);
    Vec3 x[4], centroid{0, 0, 0};
    for (int j = 0; j < k; ++j) x[j] = m.node(nodes[j]), centroid = add(centroid, scale(x[j], 1.0 / k));
    for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], centroid[i]), hi[i] = std::max(hi[i], centroid[i]);
    if (r.box && !inBox(centroid, *r.box)) continue;
    // Out of the body into the air: towards the cell the face bounds.
    const Vec3 inward = sub(m.cellCentroid(faces[id].cell), centroid);
    const auto sided = [&](Vec3 n) { return dot(n, inward) < 0 ? scale(n, -1.0) : n; };
    const auto fid = static_cast<std::int64_t>(id);
    if (k == 2) {
      const Vec3 d = sub(x[1], x[0]);
      const double l = norm(d);
      if (l > 0) addPiece({x[0], x[1], {0, 0, 0}, sided(unit(cross(kZ, d))), fid, false}, l);
      continue;
    }
    for (int j = 1; j + 1 < k; ++j) {  // a fan from node 0: one triangle, or two for a quad
      const Vec3 c2 = cross(sub(x[j], x[0]), sub(x[j + 1], x[0]));
      const double area = 0.5 * norm(c2);
      if (area > 0) addPiece({x[0], x[j], x[j + 1], sided(unit(c2)), fid, true}, area);
    }
  }
  if (pieces_.empty())
    throw InputError("release.region.box: no face of boundary \"" + r.boundary + "\" (" + std::to_string(faces.size()) +
                     " faces, centroids from " + messageVector(lo) + " to " + messageVector(hi) + " m) has its centroid in the box " +
                     (r.box ? messageVector((*r.box)[0]) + " to " + messageVector((*r.box)[1]) + " m" : std::string("(none)")) + " (" +
                     SourceLoc{case_file, r.box_line > 0 ? r.box_line : r.boundary_line, 0}.str() + ")");
}

RegionPoint RegionSampler::onPiece(const Piece& p, double s, double u1) const {
  RegionPoint q;
  q.normal = p.normal;
  q.face = p.face;
  if (r_.kind == RegionKind::Rectangle) {
    q.point = add(p.a, add(scale(r_.u, 2 * s - 1), scale(r_.v, 2 * u1 - 1)));
    q.tangent = unit(r_.u);
    return q;
  }
  if (r_.kind == RegionKind::Disk) {
    // r = R sqrt(s): the area inside radius r grows as r^2 (uniform by area).
    q.tangent = surfaceTangent(p.normal);
    const Vec3 e2 = cross(p.normal, q.tangent);
    const double rad = r_.radius * std::sqrt(s), th = 2 * std::numbers::pi * u1;
    q.point = add(p.a, add(scale(q.tangent, rad * std::cos(th)), scale(e2, rad * std::sin(th))));
    return q;
  }
  if (!p.triangle) {
    q.point = add(p.a, scale(sub(p.b, p.a), s));
    q.tangent = r_.kind == RegionKind::Boundary ? surfaceTangent(p.normal) : unit(sub(p.b, p.a));
    return q;
  }
  // Osada et al. (2002) eq 1: P = (1 - sqrt(s)) A + sqrt(s) (1 - u1) B + sqrt(s) u1 C.
  const double rs = std::sqrt(s);
  q.point = add(scale(p.a, 1 - rs), add(scale(p.b, rs * (1 - u1)), scale(p.c, rs * u1)));
  q.tangent = surfaceTangent(p.normal);
  return q;
}

RegionPoint RegionSampler::at(double u0, double u1) const {
  ICETRAJ_CHECK(!pieces_.empty(), "RegionSampler: an empty region");
  // Inverse CDF of the cumulative measure: the piece that holds u0 * total, and where in it.
  const double x = std::clamp(u0, 0.0, 1.0) * total_;
  const std::size_t k = std::min<std::size_t>(
      static_cast<std::size_t>(std::upper_bound(end_.begin(), end_.end(), x) - end_.begin()), pieces_.size() - 1);
  const double start = k == 0 ? 0.0 : end_[k - 1];
  const double s = std::clamp((x - start) / (end_[k] - start), 0.0, 1.0);
  return onPiece(pieces_[k], s, std::clamp(u1, 0.0, 1.0));
}

void placeOnRegion(const ReleaseRegion& r, const RegionPoint& p, kernel::Model model, ReleaseSpec& release) {
  const Vec3& n = p.normal;
  const Vec3& t = p.tangent;
  release.position = add(p.point, scale(n, r.standoff));
  if (r.velocity_surface) {
    // [v_t, v_n, v_b] along t, n and b = t x n (for a surface facing +y: the airplane axes).
    const Vec3 v = release.velocity, b = cross(t, n);
    release.velocity = add(scale(t, v[0]), add(scale(n, v[1]), scale(b, v[2])));
  }
  if (!r.orientation_surface) return;
  if (model != kernel::Model::Dof6) {
    release.orientation += std::atan2(t[1], t[0]);  // the chord along the surface, then the case's delta
    return;
  }
  // Body axes (x, y, z) onto (t, n x t, n); the case's attitude is taken in that frame.
  const Vec3 e2 = cross(n, t);
  const kernel::Mat3 frame{{{t[0], e2[0], n[0]}, {t[1], e2[1], n[1]}, {t[2], e2[2], n[2]}}};
  const kernel::Quat own = release.quaternion ? *release.quaternion
                           : release.euler    ? kernel::quatFromEuler((*release.euler)[0], (*release.euler)[1], (*release.euler)[2])
                                              : kernel::Quat{1, 0, 0, 0};
  release.quaternion = kernel::quatProduct(kernel::quatFromMatrix(frame), own);
  release.euler.reset();
}

}  // namespace icetraj::io
