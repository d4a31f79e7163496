#pragma once
// Points on a release region (release.region, docs/case_files.md) from a sample's uniform
// deviates, uniform by length or area, and the release state they give (standoff along the
// local normal, orientation and velocity in the local surface frame).
//
// The region is a table of pieces (segments, or triangles) with their cumulative measure: the
// first deviate picks the piece by the inverse of that cumulative distribution and, rescaled to
// the piece, places the point along it; a triangle takes the second deviate too, by the square
// root map (Osada et al. 2002 eq 1), which is uniform by area. Each map is monotone in each
// deviate, so that LHS strata and Sobol nets in the unit square stay strata of the region.
#include <cstdint>
#include <string>
#include <vector>

#include "io/case/case.hpp"

namespace icetraj::mesh {
class UnstructuredMesh;
}

namespace icetraj::io {

/// A point of a release region with its local frame.
struct RegionPoint {
  Vec3 point{0, 0, 0};    // m, on the region (before the standoff)
  Vec3 normal{0, 0, 0};   // unit, out of the body into the air (zero where the region has none)
  Vec3 tangent{0, 0, 0};  // unit, in the surface (docs/case_files.md "release.region")
  std::int64_t face = -1; // boundary: the face id (its index among the boundary's faces); else -1
};

/// A release region ready to draw from: built once per campaign (CampaignSetup), read-only after.
class RegionSampler {
 public:
  /// A segment, polyline, rectangle or disk. `planar` (model 3dof): a segment or polyline
  /// without `normal` takes the in-plane normal z x t. InputError (naming the key and `where`,
  /// "file:line") for a polyline piece along its `normal`.
  RegionSampler(const ReleaseRegion& r, bool planar, const std::string& where);
  /// A boundary region: the faces of boundary r.boundary of `m` whose centroid (node average)
  /// lies in r.box (all of them without a box). Face ids number the boundary's hull faces in the
  /// order of (the file's cell id, the cell type's local face), the box left out, so that an id
  /// does not depend on the box nor on the mesh's reordering. InputError naming the key and the
  /// case line for a name the mesh lacks (listing those it has) or a box that keeps no face.
  RegionSampler(const ReleaseRegion& r, const mesh::UnstructuredMesh& m, const std::string& case_file);

  /// The point of deviates (u0, u1) in [0, 1] (u1 unused by regions measured by length).
  RegionPoint at(double u0, double u1) const;
  /// The region's length (segment, polyline, 2-D boundary) or area (m or m^2).
  double measure() const { return total_; }
  /// Pieces the region is made of (segments or triangles; a quad face gives two).
  std::size_t pieceCount() const { return pieces_.size(); }
  const ReleaseRegion& region() const { return r_; }

 private:
  struct Piece {
    Vec3 a, b, c;       // a segment a-b, or a triangle a-b-c
    Vec3 normal;        // unit, or zero
    std::int64_t face;  // boundary face id, or -1
    bool triangle;
  };
  void addPiece(const Piece& p, double measure);
  RegionPoint onPiece(const Piece& p, double s, double u1) const;
  ReleaseRegion r_;
  std::vector<Piece> pieces_;
  std::vector<double> end_;  // cumulative measure at the end of each piece
  double total_ = 0;
};

/// The release state of a sample released at p (docs/case_files.md "release.region"): the
/// position p + standoff n; with velocity_frame: surface, release.velocity [v_t, v_n, v_b] taken
/// along the tangent t, the normal n and b = t x n; with orientation: surface, 6-DOF: the case's
/// attitude applied in the frame (t, n x t, n), so that body z lies on n and psi turns about it;
/// 3/4-DOF: delta plus the tangent's angle atan2(t_y, t_x) (the plate's chord along the surface).
void placeOnRegion(const ReleaseRegion& r, const RegionPoint& p, kernel::Model model, ReleaseSpec& release);

}  // namespace icetraj::io
