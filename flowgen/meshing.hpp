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
};
/// 2D mesh in the x-y plane (z = 0), leading edge at the origin.
mesh::RawMesh meshAirfoil(const AirfoilMeshSpec& spec);

struct WingMeshSpec {
  Section section;                 // unit chord, same section root to tip
  Planform planform;
  MeshSize size = MeshSize::Coarse;
  bool wake = false;               // embed the wake sheet behind the trailing edge
};
/// 3D mesh of the half wing on the symmetry plane z = 0, root leading edge at the origin,
/// inside a box far field. Coarse: well under 100k cells (seconds); Production: at least 1M cells.
mesh::RawMesh meshWing(const WingMeshSpec& spec);

/// Validation meshes for the potential solver (exact solutions known): the disk annulus between a
/// circle of `radius` (boundary kWall) and a concentric circle of `outer` (kFarfield), and the
/// same between spheres (tetrahedra). Element size h_wall on the body growing to h_far outside.
mesh::RawMesh meshCylinder(double radius, double outer, double h_wall, double h_far);
mesh::RawMesh meshSphere(double radius, double outer, double h_wall, double h_far);

}  // namespace icetraj::flowgen
