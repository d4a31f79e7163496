#pragma once
// The resolved case: everything a case file (docs/case_files.md) says, in SI.
// Parsing and checking live in io/case/case_file.hpp; this header is plain data so that the
// campaign driver, tests and embedding code can build a Case without YAML.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/case/criteria.hpp"
#include "io/case/release_region.hpp"
#include "kernel/types.hpp"

namespace icetraj::io {

using kernel::Vec3;

/// Where a value came from in the case file, for error messages ("cases/x.yaml:12").
struct SourceLoc {
  std::string file;
  int line = 0;    // 1-based; 0 when unknown
  int column = 0;  // 1-based; 0 when unknown
  std::string str() const;  // "file:line" (or "file" when line is unknown)
};

enum class FlowfieldType : std::uint8_t { Uniform, Analytic, Mesh };
enum class AnalyticKind : std::uint8_t { Cylinder, Sphere };

/// flowfield.generate: how to make the mesh flowfield when `file` does not exist yet (the
/// flowgen library: gmsh mesh + potential-flow solution, cached at `file`; docs/case_files.md).
struct FlowGenerateSpec {
  bool enabled = false;
  std::string geometry;                 // airfoil | wing
  std::string section = "naca23012";    // naca23012 | glc305
  std::string ice = "none";             // none | glaze (synthetic two-horn glaze shape)
  double aoa = 0;                       // rad, airfoil: section pitched nose-up about its LE
  double chord = 7.3 * 0.3048;          // m, airfoil chord
  double speed = 0;                     // m/s, freestream along +x (required)
  double mach = 0;                      // compressibility correction (0: incompressible)
  bool lift = true;                     // circulation by the Kutta condition (wake cut / sheet)
  std::string mesh = "coarse";          // coarse | production
  int line = 0;                         // line of `generate` in the case file (messages)
};

/// flowfield.data: point | cell | auto.
enum class FieldLocation : std::uint8_t { Auto, Point, Cell };

struct MeshFlowSpec {                // flowfield.type: mesh (the mesh issue reads it)
  std::string file;                  // resolved relative to the case file's folder
  std::vector<std::string> velocity{"U"};  // one vector field name, or three scalar names
  std::string density;               // optional density field name; empty: atmosphere
  /// flowfield.data: where the named fields are taken from when the file has them both at the
  /// nodes and at the cells (auto: the nodes; cell data alone is averaged to the nodes).
  FieldLocation data = FieldLocation::Auto;
  double length_scale = 1.0;         // SI metres per mesh length unit (length_unit)
  double velocity_scale = 1.0;       // SI m/s per mesh velocity unit (velocity_unit)
  double transform_scale = 1.0;
  Vec3 rotate_deg{0, 0, 0};
  Vec3 translate{0, 0, 0};           // m
  std::string outside = "stop";      // stop | freestream
  Vec3 freestream{0, 0, 0};          // m/s
  std::vector<std::string> walls;    // empty: all walls
  FlowGenerateSpec generate;         // made on first use when enabled
};

struct FlowfieldSpec {
  FlowfieldType type = FlowfieldType::Uniform;  // required in the file
  Vec3 velocity{0, 0, 0};                       // m/s: uniform velocity, or analytic freestream
  AnalyticKind analytic_kind = AnalyticKind::Cylinder;
  double radius = 0;                            // m (analytic)
  Vec3 center{0, 0, 0};                         // m (analytic)
  MeshFlowSpec mesh;
};

enum class Shape : std::uint8_t {
  SquarePlate, RectangularPlate, Box, Disk, SemicircularShell, HemisphericalShell, Mesh
};

struct FragmentSpec {
  Shape shape = Shape::SquarePlate;
  double length = 0;     // m: square side; rectangular plate / box length l (body y); shell length
  double breadth = 0;    // m: rectangular plate / box breadth b (body x, the chord)
  double thickness = 0;  // m: plate/box/disk thickness (body z); shell wall thickness
  double diameter = 0;   // m: disk, semicircular and hemispherical shell outer diameter
  std::string file;      // shape: mesh (closed triangle surface, STL or OBJ), resolved path
  double mesh_scale = 1.0;                   // SI metres per unit of the surface file
  double density = 917.0;                    // kg/m^3 (ice)
  std::optional<double> mass;                // kg override
  std::optional<std::array<double, 9>> inertia;  // kg m^2 override, body axes, row-major 3x3
  std::optional<double> reference_area;      // m^2 override (S of eqs 3.56-3.57)
  std::optional<double> reference_length;    // m override (c of eq 3.57)
};

struct AeroSpec {
  kernel::AeroModel model = kernel::AeroModel::FlatPlateEmpirical;  // required in the file
  std::string table;          // table / table6: CSV path, resolved relative to the case file
  Vec3 damping{0, 0, 0};      // N m s: Cdamp of eq 3.32 (3/4-DOF use damping[1], the pitch axis)
  bool damping_per_axis = false;  // true when the file gave [x, y, z]
  double lift_factor = 1.0;
  double drag_factor = 1.0;
  double side_force_coefficient = 0.0125;  // CD0 of eqs 3.62-3.63 (4-DOF)
  double drag_coefficient = 1.0;           // sphere_drag: constant CD on reference_area
  bool table6_fold = true;    // table6: fold (alpha, beta) into [0, 90] by the body's symmetry
};

struct ReleaseSpec {
  Vec3 position{0, 0, 0};           // m
  double orientation = 0;           // rad: 3/4-DOF delta
  std::optional<Vec3> euler;        // rad: 6-DOF [psi, theta, phi] (z-y-x)
  std::optional<kernel::Quat> quaternion;  // 6-DOF, scalar first (normalised on load)
  Vec3 velocity{0, 0, 0};           // m/s, airplane frame
  double angular_velocity = 0;      // rad/s: 3/4-DOF d(delta)/dt
  Vec3 body_rates{0, 0, 0};         // rad/s: 6-DOF [P, Q, R]
  std::optional<ReleaseRegion> region;  // release.region: replaces position (io/case/release_region.hpp)
};

struct IntegrationSpec {
  std::string method = "rk4";
  double dt = 1e-4;    // s (thesis TINC)
  double t_max = 5.0;  // s (thesis TMAX)
};

struct StopPlaneSpec {
  Vec3 point{0, 0, 0};   // m
  Vec3 normal{1, 0, 0};  // unit
};

struct StopSpec {
  std::optional<StopPlaneSpec> plane;  // absent: run to t_max
  bool on_impact = true;
  std::string impact_surfaces;         // resolved path; empty when absent
  double impact_surfaces_scale = 1.0;  // SI metres per unit of that file (default: the case's length unit)
};

enum class TargetShape : std::uint8_t { Circle, Rectangle, Polygon };

struct TargetSpec {
  std::string name;
  TargetShape shape = TargetShape::Circle;
  Vec3 center{0, 0, 0};        // m (circle, rectangle)
  double diameter = 0;         // m (circle)
  std::array<double, 2> size{0, 0};  // m (rectangle: extents along the plane's two in-plane axes)
  std::vector<Vec3> polygon;   // m (polygon: vertices on the plane)
  /// targets[].criteria: damage criteria judged on the state where a fragment hits (names unique
  /// within the target); empty: none (no criterion columns, entries or curves in the outputs).
  std::vector<CriterionSpec> criteria;
  SourceLoc loc;
};

enum class DistKind : std::uint8_t { Uniform, Normal, TruncatedNormal, Lognormal, Choice };

struct Distribution {
  DistKind kind = DistKind::Uniform;
  std::vector<double> params;  // SI: uniform [lo, hi]; normal [mean, sd]; truncated_normal
                               // [mean, sd, lo, hi]; lognormal [mu, sigma] (of ln x, x in SI);
                               // choice [a, b, ...]
};

struct VarySpec {
  std::string key;  // key path as written, e.g. "fragment.length", "release.position[1]"
  Distribution dist;
  SourceLoc loc;
};

struct DampingScaling {  // thesis eq 6.1: Cdamp = Cdamp0 (L / L0)^exponent
  double reference_length = 0;  // m
  double exponent = 2;
};

/// monte_carlo.stop_when: stop once the 95% Wilson interval of a target's hit probability is
/// narrow enough, judged on the in-order prefix of samples at chunk boundaries (deterministic).
struct StopWhenSpec {
  std::string target;         // a targets[].name
  std::string criterion;      // one of that target's criteria: P(hit and criterion) is judged; empty: P(hit)
  double ci_halfwidth = 0;    // stop when (hi - lo) / 2 < this (a probability, in (0, 0.5])
  std::int64_t min_samples = 0;  // never stop before this many samples
  SourceLoc loc;
};

/// monte_carlo.subset: subset simulation (Au & Beck 2001) of the event "the crossing point lies
/// in `target`" (and, with a criterion, "and the criterion holds").
struct SubsetSpec {
  double p0 = 0.1;                        // level probability, in (0, 0.5]
  std::int64_t samples_per_level = 1000;  // N
  int max_levels = 20;                    // levels, level 0 included
  std::string target;                     // a targets[].name
  std::string criterion;                  // a criterion of that target ("": the hit alone)
  SourceLoc loc, target_loc, criterion_loc;
};

struct MonteCarloSpec {
  std::int64_t samples = 1;
  std::uint64_t seed = 1;
  std::string sampling = "random";  // random | lhs | sobol
  std::vector<VarySpec> vary;
  std::optional<DampingScaling> damping_scaling;
  std::optional<StopWhenSpec> stop_when;  // absent: run all samples
  std::string method = "monte_carlo";     // monte_carlo | subset_simulation
  SourceLoc method_loc;
  std::string sensitivity;                // "" | "sobol": a Saltelli design of samples (d + 2) rows
  SourceLoc sensitivity_loc;
  std::optional<SubsetSpec> subset;       // method subset_simulation
};

struct OutputSpec {
  std::string dir = "out";          // relative to the working directory
  int trajectories = 20;            // written in full
  std::vector<double> footprint_bins;  // m: one value (2D cases) or two
  bool plots = true;
};

/// A whole case, resolved to SI. Defaults are those of docs/case_files.md.
struct Case {
  SourceLoc loc;                 // the case file
  int schema = 1;
  std::string name;
  bool units_us = false;         // units: us (else si): how bare numbers were read; outputs stay SI
  kernel::Model model = kernel::Model::Dof3;  // required in the file
  // atmosphere (ISA)
  double pressure_altitude = 0;        // m
  std::optional<double> temperature;   // K
  std::optional<double> density;       // kg/m^3, overrides both
  FlowfieldSpec flowfield;
  Vec3 gravity{0, -9.80665, 0};        // m/s^2, airplane frame
  FragmentSpec fragment;
  AeroSpec aero;
  ReleaseSpec release;
  IntegrationSpec integration;
  StopSpec stop;
  std::vector<TargetSpec> targets;
  std::optional<MonteCarloSpec> monte_carlo;  // absent: one deterministic trajectory
  OutputSpec output;
};

}  // namespace icetraj::io
