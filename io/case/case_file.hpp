#pragma once
// Reading and checking case files (docs/case_files.md) into io::Case, and the numeric-key registry that
// Monte Carlo uses to vary any numeric key.
//
// Every problem is an icetraj::InputError "<key.path>: <what> (<file>:<line>)", e.g.
//   fragment.length: expected a length, got "abc" (cases/x.yaml:12)
// and it is raised before any work starts. Unknown keys are rejected at every level.
//
// Decisions beyond docs/case_files.md (see also io/case/units.hpp):
// - Bare angles are degrees in both unit systems, and so a bare angular velocity is deg/s.
// - A key whose value is empty (`stop:` with everything below commented out) is an empty
//   section; for a scalar key it is an error.
// - 6dof release.orientation absent: euler [0, 0, 0] (identity). The quaternion is normalised.
// - 3/4-DOF release.angular_velocity and aero.damping are scalars; 6dof angular_velocity is
//   [P, Q, R] and damping a scalar (all three axes) or [x, y, z] (damping_per_axis).
// - fragment.scale (shape: mesh) is the length of one unit of the surface file ("1 mm"; a bare
//   number takes the unit system's length); default 1 m. flowfield.length_unit and
//   velocity_unit default to m and m/s whatever `units:` says. flowfield.transform.translate is
//   a length vector (bare numbers per the unit system), stored in m; rotate_deg is in degrees.
// - monte_carlo.vary: the numbers take the varied key's dimension (bare per the unit system);
//   a normal / truncated_normal sd is read as a difference (temperatures: no offset);
//   lognormal [mu, sigma] are plain numbers, mu the mean of ln(x) with x in SI.
//   uniform / truncated_normal bounds and choice values must respect the key's range (> 0 for
//   sizes, densities, dt, ...); a normal distribution is not checked against it.
// - An optional key the case leaves out (atmosphere.temperature, fragment.mass, ...) may be
//   varied: the resolved Case leaves it unset, and numericKey(Case&) sets it for each sample.
//   fragment.inertia[i] can be varied only when the case gives fragment.inertia; 6dof
//   quaternion components cannot be varied (vary release.euler[i]).
#include <string>
#include <string_view>
#include <vector>

#include "io/case/case.hpp"
#include "io/case/units.hpp"

namespace icetraj::io {

/// One case-file key set from outside the file: its key path and its value as YAML text with its
/// unit, as a case file writes it ("fragment.thickness", "0.3 in"; "release.position",
/// "[-0.3 ft, 0.4 ft, 0]"; "monte_carlo.samples", "5000"). A bare number takes the unit system's
/// unit, as in the file. Paths may index lists ("release.position[1]", "targets[0].name") and may
/// name keys the file leaves out (the sections they need are added).
struct CaseOverride {
  std::string key;
  std::string value;
};

/// Reads, parses and checks a case file. Also checks that the files it names exist.
Case loadCase(const std::string& path);

/**
 * loadCase with the overrides set into the file's YAML, in order (a later one wins), before any
 * check: an override gets the file's own checks and messages, located at the override instead of a
 * line ("fragment.thickness: must be > 0, got \"-1 in\" (override fragment.thickness = \"-1 in\"
 * on cases/x.yaml)"). A malformed key path, value YAML that does not parse, or a path through a
 * value that is not a mapping (or past a list's end) is an InputError naming the override too.
 */
Case loadCase(const std::string& path, const std::vector<CaseOverride>& overrides);

/**
 * A case from YAML text, checked as loadCase checks a file (the files it names must exist), with
 * overrides as above. `name` is what messages call the text ("<name>:<line>"); relative paths
 * (flowfield.file, aero.table, ...) start from `base_dir` ("" : the working folder).
 */
Case parseCaseText(const std::string& yaml, const std::string& name, const std::string& base_dir,
                   const std::vector<CaseOverride>& overrides = {});

/**
 * Parses and checks case-file text. `filename` is used in messages and as the base of relative
 * paths (flowfield.file, aero.table, fragment.file, stop.impact_surfaces resolve against its
 * folder; output.dir is left relative to the working directory). Unlike loadCase, it does not
 * check that the named files exist.
 */
Case parseCase(const std::string& yaml_text, const std::string& filename);

/**
 * A pointer into `c` for a numeric key path, or nullptr if the path names no numeric key. Paths are those of the case file, with [i] (and
 * [i][j]) indices: "fragment.length", "aero.damping[1]", "release.position[1]",
 * "release.euler[0]" (alias "release.orientation.euler[0]"), "release.angular_velocity[2]"
 * (6dof body rates; alias "release.body_rates[2]"), "fragment.inertia[1]" (principal moment,
 * the diagonal) or "fragment.inertia[0][1]", "stop.plane.point[0]", "stop.plane.at" (for an
 * axis-aligned plane), "integration.dt", "flowfield.velocity[0]", ...
 * "aero.damping" (no index) returns &damping[0]: when !damping_per_axis the campaign copies
 * damping[0] to all three axes after setting it.
 * @warning An optional value that `c` leaves out (atmosphere.temperature / density,
 *   fragment.mass / reference_area / reference_length) is set to NaN so that the pointer has
 *   something to point to: call this overload only to write the value. Other optional parts
 *   (fragment.inertia, release.euler / quaternion, stop.plane) are never created: nullptr.
 * @param dim if not null, receives the key's dimension (what its numbers in the file mean).
 */
double* numericKey(Case& c, std::string_view path, Dimension* dim = nullptr);
/// Read-only numericKey: nullptr also for any optional value that `c` leaves out; never writes.
const double* numericKey(const Case& c, std::string_view path, Dimension* dim = nullptr);

/// The resolved case as a JSON object, SI units and radians (for summary.json).
std::string caseToJson(const Case& c);

/// Names as the case file spells them.
std::string_view toString(Shape s);
std::string_view toString(FlowfieldType t);
std::string_view toString(AnalyticKind k);
std::string_view toString(FieldLocation l);
std::string_view toString(TargetShape s);
std::string_view toString(DistKind k);

}  // namespace icetraj::io
