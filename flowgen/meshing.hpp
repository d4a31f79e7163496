#pragma once
// Unstructured meshes of the thesis' geometries with gmsh's C++ API (libgmsh): 2D airfoils
// (triangles with a quad layer at the wall) and the 3D wing (tetrahedra with prism layers at the
// wall). The result is a mesh::RawMesh in metres, the same contract the file readers fulfil,
// with named boundary sets, plus the embedded wake cut that the potential solver needs for lift.
#include <string>

#include "flowgen/geometry.hpp"
#include "mesh/raw_mesh.hpp"

namespace icetraj::flowgen {

/// Boundary and interior face-set names used by every mesh made here.
inline constexpr const char* kWall = "wall";          // 2D airfoil surface (clean or iced)
inline constexpr const char* kWing = "wing";          // 3D wing surface
inline constexpr const char* kSymmetry = "symmetry";  // 3D root plane (slip wall, not an impact)
inline constexpr const char* kFarfield = "farfield";
/// Interior faces (lines in 2D, triangles in 3D) from the trailing edge to the outflow
/// boundary: the cut across which the potential jumps by the circulation. Not on the hull, so
/// buildMesh() ignores it; the potential solver reads it from the RawMesh.
inline constexpr const char* kWake = "wake";

enum class MeshSize { Coarse, Production };

struct AirfoilMeshSpec {
  Section section;                 // unit chord
  double chord = 7.3 * 0.3048;     // m
  double aoa_deg = 0;              // section rotated nose-up by this about its leading edge
  double farfield_radius = 20;     // chords, circle centred on the mid chord
  MeshSize size = MeshSize::Coarse;
  bool wake = true;                // embed the wake cut (straight, along +x from the TE)
  std::string write_msh;           // if not empty: also write gmsh's mesh there (.msh, for looking at it)
};
/// 2D mesh in the x-y plane (z = 0), leading edge at the origin. Boundary sets kWall, kFarfield and
/// (spec.wake) kWake: the lines of the wake cut ordered as a chain from the trailing-edge node of
/// the wall (edge k ends where edge k + 1 starts) to a node on the far-field circle. The cut runs
/// one quad-layer thickness along the trailing-edge bisector, then straight along +x.
mesh::RawMesh meshAirfoil(const AirfoilMeshSpec& spec);

struct WingMeshSpec {
  Section section;                 // unit chord, same section root to tip
  Planform planform;
  MeshSize size = MeshSize::Coarse;
  bool wake = false;               // embed the wake sheet behind the trailing edge (kWake: quads in
                                   // the prism layers, then triangles to the outflow face)
  std::string write_msh;           // if not empty: also write gmsh's mesh there (.msh, for looking at it)
};
/// 3D mesh of the half wing on the symmetry plane z = 0, root leading edge at the origin,
/// inside a box far field. Coarse: well under 100k cells (seconds); Production: at least 1M cells.
/// Box: x from -5 to +12 root chords, y +-6 root chords, z from 0 to 3 semispans. Boundary sets
/// kWing (the whole wing surface with its flat tip cap), kSymmetry, kFarfield (the other five box
/// faces) and, with spec.wake, kWake: interior faces from the upper trailing-edge corner line of
/// the wing (through the prism layers, then along +x) to the outflow face x = 12 root chords, from
/// the symmetry plane to a free edge just outboard of the tip. Tetrahedra and wedges (prism layers
/// on the wing). For the prism layers the trailing edge is cut square at 99% chord and the wing
/// stands on a root strip a few mm wide (the planform moved outboard by it): wing_mesh.cpp says why.
mesh::RawMesh meshWing(const WingMeshSpec& spec);

/// Validation meshes for the potential solver (exact solutions known): the disk annulus between a
/// circle of `radius` (boundary kWall) and a concentric circle of `outer` (kFarfield), and the
/// same between spheres (tetrahedra). Element size h_wall on the body growing to h_far outside.
mesh::RawMesh meshCylinder(double radius, double outer, double h_wall, double h_far);
mesh::RawMesh meshSphere(double radius, double outer, double h_wall, double h_far);

/// A Karman-Trefftz airfoil (the conformal image of a circle, exact potential flow known) for the
/// Kutta-condition test: circle of radius a about zeta_c = b (-centre_x + i centre_y) through the
/// trailing-edge point zeta = b, mapped by z = n b [(zeta+b)^n + (zeta-b)^n] / [(zeta+b)^n -
/// (zeta-b)^n], n = 2 - te_angle/pi (te_angle = 0: the Joukowski airfoil z = zeta + b^2/zeta).
/// z ~ zeta at infinity, so the circulation of the Kutta flow at angle alpha is the circle's:
/// Gamma = 4 pi a U sin(alpha + beta), a = b |1 + centre_x - i centre_y|, beta = atan(centre_y / (1 + centre_x)).
struct KarmanTrefftzSpec {
  double b = 0.25;              // m: the mapped chord is about 4 b
  double centre_x = 0.08;       // circle centre offset (thickness), units of b
  double centre_y = 0.08;       // circle centre offset (camber), units of b
  double te_angle_deg = 10;     // trailing-edge angle
  int points = 400;             // contour points (uniform in the circle's angle)
  double farfield_radius = 20;  // m, circle centred on the mid chord
  double h_wall = 0.01;         // m, element size on the wall ...
  double h_far = 1;             // ... growing linearly with the distance to h_far at the far field
  bool fill_inside = false;     // also mesh the airfoil's interior (for building 3D test wings)
};
/// The Karman-Trefftz contour as a Section, in metres (not unit chord): counterclockwise from the
/// trailing edge (index 0, once), `points` points.
Section karmanTrefftzContour(const KarmanTrefftzSpec& spec);
/// Triangle mesh around it: boundary sets kWall, kFarfield and the wake cut kWake (straight along
/// +x from the trailing edge to the far field). Element size h_wall near the section (h_wall / 5
/// at the trailing edge), growing linearly to h_far at the far field.
mesh::RawMesh meshKarmanTrefftz(const KarmanTrefftzSpec& spec);

}  // namespace icetraj::flowgen
