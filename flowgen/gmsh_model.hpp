#pragma once
// A thin layer over gmsh's global C++ API: a scoped session, and the current model's mesh as a
// mesh::RawMesh (VTK node order, metres, boundary sets from physical groups). Kept out of the
// public headers so that only flowgen's .cpp files see gmsh.h.
#include <string>

#include "mesh/raw_mesh.hpp"

namespace icetraj::flowgen {

/// gmsh is one global state: a session initialises it (quiet), adds a model and finalises it on
/// destruction. Not reentrant: one session at a time per process (GmshSession throws otherwise).
class GmshSession {
 public:
  explicit GmshSession(const std::string& model_name, int verbosity = 0);
  ~GmshSession();
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;
};

/**
 * The current model's mesh: every node (renumbered 0..n-1), the elements of dimension `dim` as the
 * cells, and one BoundarySet per physical group of dimension dim - 1, named by the group's name
 * (or its number). gmsh's prism becomes VTK's wedge (0,2,1,3,5,4); the other linear types are
 * VTK's order already. Throws icetraj::InputError for higher-order or unknown element types.
 * `source` names the mesh in later messages.
 */
mesh::RawMesh rawMeshFromGmsh(int dim, const std::string& source);

}  // namespace icetraj::flowgen
