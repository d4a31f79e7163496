#pragma once
// Incompressible potential flow on an unstructured mesh (issue 4): P1/isoparametric finite
// elements for the velocity potential, sparse assembly, CHOLMOD Cholesky (or IC-preconditioned CG
// for large 3D meshes), node velocities by gradient recovery; lift through the Kutta condition on a
// wake cut (2D) or sheet (3D, per spanwise station). The formulation is documented in potential.cpp.
#include <string>
#include <vector>

#include "kernel/types.hpp"
#include "mesh/raw_mesh.hpp"

namespace icetraj::flowgen {

/// How the SPD system is solved. Cholesky: CHOLMOD (exact, one factorisation for all right-hand
/// sides). ConjugateGradient: Eigen's CG preconditioned by incomplete Cholesky (far less memory
/// on large 3D meshes). Auto: Cholesky, except 3D systems above cg_threshold unknowns with at most
/// 32 right-hand sides (CG solves each one afresh, one per thread; the production wing's 25 took
/// about the time CHOLMOD took, in half the memory; potential.cpp useConjugateGradient).
enum class LinearSolver { Auto, Cholesky, ConjugateGradient };

struct PotentialOptions {
  kernel::Vec3 freestream{1, 0, 0};  // m/s (z ignored in 2D)
  /// Boundaries with the freestream imposed (Dirichlet phi = U . x, plus the circulation's vortex
  /// in 2D lifting flow); every other named boundary is an impermeable wall (natural condition).
  std::vector<std::string> farfield{"farfield"};
  /// Slip planes (impermeable like walls, natural condition) that are not part of the body: a 3D
  /// wake sheet's trailing edge is where the sheet meets the body, not these.
  std::vector<std::string> symmetry{"symmetry"};
  /// Interior face set across which the potential jumps by the circulation (see meshing.hpp).
  /// Absent from the mesh or kutta = false: non-lifting flow.
  std::string wake = "wake";
  bool kutta = true;
  /// 2D lifting flow: the far field carries the circulation's point-vortex potential (true), or
  /// plain U . x (false; an error of order chord / farfield radius in Gamma).
  bool farfield_vortex = true;
  /// Reference chord (m) and span (m, 3D) for the lift coefficient.
  double reference_chord = 1;
  double reference_span = 1;
  /// Freestream Mach number for the Prandtl-Glauert correction, in [0, 1): perturbation velocities,
  /// circulation and CL divided by sqrt(1 - M^2) (small-perturbation theory); 0: off (bit-identical).
  double mach = 0;
  /// 3D wake sheet: the trailing-edge nodes are grouped into at most this many spanwise stations
  /// (one unknown circulation, one right-hand side and one Kutta condition each), placed at
  /// trailing-edge nodes nearest to targets cosine-clustered toward the tip (the end with the
  /// sheet's free edge; both ends when that is not clear), the root and tip-most separable nodes
  /// always among them. The jump is piecewise linear in span between them (and falls to zero at
  /// the free edge, as with every station). The Kutta condition of a station is taken on the wall
  /// cells of the trailing-edge nodes nearest to it. <= 0: every trailing-edge node is a station.
  /// 24 moves the coarse GLC-305 wing's CL by 9% from all 149 stations (tests/flowgen/potential_test.cpp)
  /// and makes the production wing one CG solve per station, not per trailing-edge node.
  int max_wake_stations = 24;
  LinearSolver linear_solver = LinearSolver::Auto;
  long long cg_threshold = 50000;  // Auto: unknowns above which a 3D system goes to CG
  double cg_tolerance = 1e-10;     // CG: relative residual to reach
};

struct PotentialResult {
  std::vector<double> velocity;  // 3 per RawMesh node, m/s
  double residual = 0;           // relative residual of the linear solve(s)
  double lift_coefficient = 0;   // 2D: Kutta-Joukowski, CL = 2 Gamma / (U c)
  double circulation = 0;        // m^2/s, clockwise seen from +z (positive for lift along +y)
  /// 3D with a wake: Gamma at each spanwise station (the trailing-edge nodes with cells on both
  /// sides of the sheet, in span order); circulation is then their spanwise mean and
  /// lift_coefficient = 2 int Gamma ds / (U reference_chord reference_span).
  std::vector<double> span_circulation;
  /// 3D with a wake: the span coordinate (m, along the trailing edge's largest extent) of each
  /// station of span_circulation.
  std::vector<double> span_position;
  long long unknowns = 0;
  long long nonzeros_factor = 0;  // Cholesky: nnz(L); CG: nnz of the incomplete factor
  int cg_iterations = 0;          // CG: the most iterations of any right-hand side (0: Cholesky)
  double wall_time_s = 0;
  /// True when the Kutta condition was applied (a wake set in the mesh and kutta = true).
  bool lifting = false;
  /// Remarks on the solve, or "".
  std::string note;
};

/// Solve on `mesh` (its cells; its boundary sets name farfield, walls and wake). Cells may be of
/// any linear type and either orientation. Throws icetraj::InputError for a mesh the solver cannot
/// use (no far field, a wake that does not start at a wall, a singular system).
PotentialResult solvePotential(const mesh::RawMesh& mesh, const PotentialOptions& options);

}  // namespace icetraj::flowgen
