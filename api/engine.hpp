#pragma once
// The embedding layer (issue 17): the engine as C++ classes that a host program drives: cases and
// campaigns, flowfields (uniform, read from a file, or built from the host's arrays, whose
// solution the host replaces in place between calls), batches of fragments stepped to the host's
// times, and sampling. The C API (icetraj.h) is a thin wrapper over these, and the Python module
// binds them.
//
// Every argument is checked here: bad input throws icetraj::InputError whose message names the
// argument and the index at fault ("connectivity[68] = 900 (cell 17): node out of range (0..899)",
// "u[52] = nan (node 17): not finite"); a call that the object's state does not allow throws
// StateError, a kind of InputError. SI units and airplane axes throughout; arrays of points and
// vectors are interleaved (x0, y0, z0, x1, ...); node and cell indices are 0-based and the host's
// own (as it gave them, whatever icetraj renumbers inside).
//
// Threads: a Field may be sampled and advanced through by several threads at once while no thread
// changes it (setVelocity, setDensity); every other object belongs to one thread at a time.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/campaign/campaign.hpp"
#include "io/case/case.hpp"
#include "io/case/case_file.hpp"
#include "io/results/tally.hpp"
#include "kernel/batch.hpp"
#include "kernel/error.hpp"
#include "kernel/flowfield.hpp"
#include "kernel/integrator.hpp"
#include "kernel/types.hpp"

namespace icetraj::mesh {
class MeshFlowField;
}

namespace icetraj::api {

using kernel::Vec3;

/// A call that the object's state does not allow (a state of another model, a batch not started).
class StateError : public InputError {
 public:
  using InputError::InputError;
};

// ---- threads ------------------------------------------------------------------------------------

/// The OpenMP threads that campaigns and sampling use, for every thread of the process; 0 (the
/// default): OpenMP's own count (OMP_NUM_THREADS, else every core). InputError when < 0.
void setThreads(int threads);
/// The count setThreads() set (0: OpenMP's own).
int threads();

// ---- cases and campaigns ------------------------------------------------------------------------

/// A checked case (docs/case_files.md) and the key overrides applied to it.
class Case {
 public:
  /// Reads and checks a case file (the files it names must exist).
  static Case load(const std::string& path);
  /// A case from YAML text; relative paths in it start from base_dir ("": the working folder).
  static Case fromYaml(const std::string& yaml, const std::string& base_dir = "");

  /// Sets one key by its case-file path and value text with its unit, as a case file writes it
  /// ("fragment.thickness", "0.3 in"); the case is checked again with every override so far, and
  /// is unchanged when that fails (the case file's messages, naming the override).
  void set(const std::string& key, const std::string& value);

  /// The resolved case (SI).
  const io::Case& resolved() const { return *case_; }
  /// The resolved case as JSON (SI): summary.json's "case" member.
  std::string json() const;
  const std::vector<io::CaseOverride>& overrides() const { return overrides_; }

 private:
  Case() = default;
  std::shared_ptr<const io::Case> parse(const std::vector<io::CaseOverride>& overrides) const;
  std::string path_;          // the file, or empty for text
  std::string yaml_, base_dir_;  // the text and its folder
  std::vector<io::CaseOverride> overrides_;
  std::shared_ptr<const io::Case> case_;
};

/// How run() runs a case.
struct RunOptions {
  /// Where to write the outputs icetraj-batch writes (samples.csv, summary.json, ...); none: the
  /// results stay in memory and nothing is written.
  std::optional<std::string> out_dir;
  int threads = 0;    // 0: setThreads()'s count
  bool quiet = true;  // no progress or load notes on stderr
};

/// A target's hit probability and its 95% Wilson interval.
struct Probability {
  double p = 0, low = 0, high = 1;
};

/// What a campaign gave: the rows of samples.csv by column, the targets' probabilities, summary.json.
class Result {
 public:
  std::int64_t sampleCount() const { return std::int64_t(res_.samples.size()); }
  /// samples.csv's columns, in its order ("sample", the varied keys, "status", "t", ..., the
  /// targets, with release.region "x0", "y0", "z0" (and "face"), "reason").
  const std::vector<std::string>& columnNames() const { return columns_; }
  /// A numeric column by its samples.csv name into out (sampleCount() values): the values that
  /// samples.csv holds, bit for bit; "status" as kernel::Status codes (0 active .. 5 failed), a
  /// target's column 0 or 1. InputError for an unknown name, "reason" (text: reason()) or a wrong
  /// length.
  void column(std::string_view name, std::span<double> out) const;
  std::vector<double> column(std::string_view name) const;
  /// Why sample i failed ("" unless its status is failed).
  const std::string& reason(std::int64_t sample) const;
  /// A target of the case by name.
  Probability probability(std::string_view target) const;
  /// summary.json's text (what it holds when the outputs are written).
  const std::string& summaryJson() const { return res_.summary_json; }
  /// The stop plane's crossing histogram (footprint.csv's), when the case has a stop plane.
  const std::optional<io::Footprint>& footprint() const { return res_.footprint; }
  /// Everything the campaign gave (the rows, the recorded trajectories, counts).
  const io::CampaignResult& campaign() const { return res_; }
  const io::Case& resolvedCase() const { return *case_; }

 private:
  friend Result run(const Case& c, const RunOptions& opt);
  std::shared_ptr<const io::Case> case_;
  io::CampaignResult res_;
  std::vector<std::string> columns_;
};

/// Runs the case's trajectory or Monte Carlo campaign: the samples are those icetraj-batch
/// gives for the case, bit for bit. Threads: OpenMP, as RunOptions says.
Result run(const Case& c, const RunOptions& opt = {});

// ---- flowfields ---------------------------------------------------------------------------------

/// What a point outside a mesh gets.
enum class Outside : std::uint8_t {
  Stop,        // lanes end (left_domain); sampling gives NaN
  Freestream,  // the freestream velocity
};

/// How Field::read takes a file's solution.
struct ReadOptions {
  /// The velocity field's name, or three scalar fields "Ux,Uy,Uz".
  std::string velocity = "U";
  double length_scale = 1.0;    // m per file length unit
  double velocity_scale = 1.0;  // m/s per file velocity unit
};

/// The air that batches fly through and that sample() gives.
class Field {
 public:
  /// The same velocity u (m/s) everywhere.
  static Field uniform(const Vec3& u);
  /// A CFD file any reader takes (.vtu .vtk .msh .su2 .cgns, Tecplot ASCII); walls by
  /// docs/case_files.md's default rule. The file's node order is the host's (setVelocity).
  static Field read(const std::string& path, const ReadOptions& options = {});

  Field(Field&&) noexcept;
  Field& operator=(Field&&) noexcept;
  ~Field();

  /// Replaces the node velocity in place (3 nodeCount() values, m/s, the host's node order;
  /// a uniform field takes 3: its velocity): the mesh and its locator are kept, and batches
  /// stepped before read the new air from their next step on.
  void setVelocity(std::span<const double> u);
  /// Replaces (or adds) the node density (nodeCount() values, kg/m^3, > 0). Mesh fields only.
  void setDensity(std::span<const double> rho);

  /// The velocity at n points (xyz: 3n values in; uvw: 3n out) on setThreads()'s threads, and
  /// optionally (cell: n values, or empty) the cell holding each point. Outside the mesh, behind a
  /// wall, or where the inverse map failed: uvw NaN (the freestream outside, with
  /// Outside::Freestream) and cell -1. A uniform field gives its velocity and cell -1.
  void sample(std::span<const double> xyz, std::span<double> uvw, std::span<std::int64_t> cell = {}) const;

  /// 0 for a uniform field.
  std::int64_t nodeCount() const;
  std::int64_t cellCount() const;
  /// 2 or 3 (3 for a uniform field).
  int dimension() const;
  const std::vector<std::string>& boundaryNames() const { return boundaries_; }
  /// The engine's flowfield (for a kernel::Integrator).
  const kernel::FlowField& flow() const { return *flow_; }
  /// The mesh flowfield, or null for a uniform field.
  const mesh::MeshFlowField* meshFlow() const { return mesh_; }

 private:
  friend class FieldBuilder;
  Field() = default;
  void setMesh(std::unique_ptr<mesh::MeshFlowField> m);
  std::unique_ptr<kernel::FlowField> flow_;
  mesh::MeshFlowField* mesh_ = nullptr;  // flow_, when it is a mesh
  std::vector<std::string> boundaries_;
};

/// A mesh from the host's arrays, given piece by piece and checked as it comes (nodes first).
class FieldBuilder {
 public:
  /// dimension: 2 (triangles, quads in the x-y plane) or 3.
  explicit FieldBuilder(int dimension);
  ~FieldBuilder();
  FieldBuilder(FieldBuilder&&) noexcept;
  FieldBuilder& operator=(FieldBuilder&&) noexcept;

  /// The node coordinates (3 per node, m), finite.
  void nodes(std::span<const double> xyz);
  /// The cells: VTK type ids (5 triangle, 9 quad, 10 tetra, 12 hexahedron, 13 wedge, 14 pyramid),
  /// offsets (cells + 1, from 0, rising by the type's node count) and node indices. After nodes().
  void cells(std::span<const std::int32_t> types, std::span<const std::int64_t> offsets,
             std::span<const std::int64_t> connectivity);
  /// A named set of boundary faces (3 lines in 2D; 5 triangles, 9 quads in 3D), given as the cells
  /// are; walls are struck by fragments, other boundaries are open. After nodes().
  void boundary(const std::string& name, bool is_wall, std::span<const std::int32_t> types,
                std::span<const std::int64_t> offsets, std::span<const std::int64_t> connectivity);
  /// The node velocity (3 per node, m/s), required; after nodes().
  void velocity(std::span<const double> u);
  /// The node density (1 per node, kg/m^3, > 0), optional; after nodes().
  void density(std::span<const double> rho);
  /// Outside the mesh: Stop (the default) or the freestream velocity (m/s).
  void outside(Outside policy, const Vec3& freestream = {0, 0, 0});
  /// The checked mesh and its locator (a cell inverted, of zero volume, or a face shared by three
  /// cells is named by its index). The builder may be reused or dropped afterwards.
  Field build() const;

 private:
  struct Parts;
  std::unique_ptr<Parts> parts_;
};

// ---- batches ------------------------------------------------------------------------------------

/// A mass-properties shape for Batch::setPlate (thesis section 3.3).
enum class PlateShape : std::uint8_t { Square, Rectangular };

/// Where and how a lane ended.
struct LaneEnd {
  double t = 0;           // s
  Vec3 position{0, 0, 0};  // m: the crossing, the impact point, or where the lane stopped
  Vec3 velocity{0, 0, 0};  // m/s
  std::string boundary;    // an impact's boundary name ("" for other ends, or where not known)
};

/**
 * n fragments of one model and aerodynamic model, stepped together through a Field to the host's
 * times. Parameters and states are set by name as structure-of-arrays columns (n values each).
 * Parameters take effect at start(); states may be set at any time (a running lane flies on from
 * them).
 */
class Batch {
 public:
  /// aero must suit the model: FlatPlateEmpirical (3/4-DOF), FlatPlate6Dof (6-DOF), SphereDrag,
  /// None. InputError for n < 1.
  Batch(kernel::Model model, kernel::AeroModel aero, std::int64_t n);

  kernel::Model model() const { return lanes_.model(); }
  kernel::AeroModel aero() const { return cfg_.aero; }
  std::int64_t size() const { return std::int64_t(lanes_.size()); }

  /// The RK4 step dt (s, > 0), t_max (s, > 0), gravity (m/s^2), the air density where the field
  /// gives none (kg/m^3, > 0). Defaults 1e-4, 5, (0, -9.80665, 0), 1.225.
  void setIntegration(double dt, double t_max, const Vec3& gravity, double air_density);
  /// A lane that crosses the plane through point with normal ends with status Crossed.
  void setStopPlane(const Vec3& point, const Vec3& normal);
  /// A parameter column: "mass" (kg), "ixx" "iyy" "izz" "ixy" "iyz" "ixz" (kg m^2, body axes),
  /// "area" (m^2), "chord" (m), "damping_x" "damping_y" "damping_z" (N m s), "lift_factor",
  /// "drag_factor", "air_density" (kg/m^3, 0: the batch's).
  void setParam(std::string_view name, std::span<const double> values);
  /// Mass, inertia, area and chord of a plate for every lane (m, m, m, kg/m^3; breadth unused for
  /// a square plate).
  void setPlate(PlateShape shape, double length, double breadth, double thickness, double density);
  /// A state column: "t" (s), "x" "y" "z" (m), "u" "v" "w" (m/s); 3/4-DOF "delta" (rad),
  /// "delta_rate" (rad/s); 6-DOF "q1" "q2" "q3" "q4" (unit quaternion, scalar first), "p" "q" "r"
  /// (rad/s, body rates). A name of the other model's states is a StateError.
  void setState(std::string_view name, std::span<const double> values);
  void getState(std::string_view name, std::span<double> values) const;

  /// Every lane active from its state and time (status Active, event cleared), with the
  /// parameters set; a lane whose parameters or quaternion are unusable is named.
  void start();
  /**
   * Steps every active lane by whole steps of dt while its time t stays within t_end (t + dt <=
   * t_end + 1e-6 dt: the slack absorbs round-off accumulated in t), in field f (kernel::Integrator
   * ::advance). Calls to t_1 < t_2 < ... < T give the lanes the bits of one call to T. On the
   * calling thread. StateError before start().
   */
  void advance(const Field& f, double t_end);

  /// Lane i's status.
  kernel::Status status(std::int64_t lane) const;
  /// Every lane's status as its code (0 active .. 5 failed) into out (size() values).
  void statuses(std::span<std::int32_t> out) const;
  /// Where lane i ended (StateError while it is active).
  LaneEnd end(std::int64_t lane) const;
  /// The boundary lane i struck (end().boundary), kept by the batch until its next start or advance.
  const std::string& boundaryOf(std::int64_t lane) const { return boundary_[laneIndex(lane)]; }

  /// The lanes themselves (for benchmarks and tests).
  const kernel::ParticleBatch& lanes() const { return lanes_; }
  const kernel::IntegratorConfig& config() const { return cfg_; }

 private:
  std::size_t laneIndex(std::int64_t lane) const;
  kernel::IntegratorConfig cfg_;
  kernel::ParticleBatch lanes_;
  std::vector<kernel::FragmentParams> params_;
  std::vector<std::string> boundary_;  // an impact lane's boundary name
  std::vector<kernel::Status> before_;  // advance's workspace: the statuses before the call
  bool started_ = false;
};

}  // namespace icetraj::api
