#pragma once
// Incompressible potential flow on an unstructured mesh (issue 4): P1/isoparametric finite
// elements for the velocity potential, sparse assembly, CHOLMOD Cholesky, node velocities by
// gradient recovery; lift through the Kutta condition on a wake cut.
#include <string>
#include <vector>

#include "kernel/types.hpp"
#include "mesh/raw_mesh.hpp"

namespace icetraj::flowgen {

struct PotentialOptions {
  kernel::Vec3 freestream{1, 0, 0};   // m/s (z ignored in 2D)
  /// Boundaries with the freestream imposed (Dirichlet phi = U.x, or flux; the solver documents
  /// which); every other named boundary is an impermeable wall (natural condition).
  std::vector<std::string> farfield{"farfield"};
  /// Interior face set across which the potential jumps by the circulation (see meshing.hpp).
  /// Absent from the mesh or kutta = false: non-lifting flow.
  std::string wake = "wake";
  bool kutta = true;
  /// Reference chord (m) and span (m, 3D) for the lift coefficient.
  double reference_chord = 1;
  double reference_span = 1;
  /// Freestream Mach number for the Prandtl-Glauert/Goethert compressibility correction; 0: off.
  double mach = 0;
};

struct PotentialResult {
  std::vector<double> velocity;       // 3 per RawMesh node, m/s
  double residual = 0;                // relative residual of the linear solve(s)
  double lift_coefficient = 0;        // 2D: Kutta-Joukowski, CL = 2 Gamma / (U c)
  double circulation = 0;             // m^2/s (2D)
  std::vector<double> span_circulation;  // 3D with a wake: per spanwise station
  long long unknowns = 0;
  long long nonzeros_factor = 0;
  double wall_time_s = 0;
};

/// Solve on `mesh` (its cells; its boundary sets name farfield, walls and wake). Cells may be of
/// any linear type and either orientation. Throws icetraj::InputError for a mesh the solver cannot
/// use (no far field, a wake that does not start at a wall, a singular system).
PotentialResult solvePotential(const mesh::RawMesh& mesh, const PotentialOptions& options);

}  // namespace icetraj::flowgen
