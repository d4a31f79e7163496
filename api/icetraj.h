/*
 * icetraj.h: the C API of icetraj (C99), for solvers that embed the trajectory engine.
 *
 * Conventions
 * - Every call returns an icetraj_status (ICETRAJ_OK = 0). On any other value,
 *   icetraj_last_error() gives this thread's message, which names the argument (and the index in
 *   an array) or the file, line and key at fault. No call aborts or exits the host process, and no
 *   C++ exception crosses this boundary.
 * - Handles are opaque; each *_new / *_load / *_read / *_build / icetraj_run gives one that the
 *   host frees with the matching *_free (NULL is accepted and ignored).
 * - SI units throughout (m, kg, s, rad, K), airplane axes. Arrays are the host's: icetraj reads them
 *   during the call and keeps no pointer to them. Arrays of points or vectors are interleaved
 *   (x0, y0, z0, x1, ...). Node and cell indices are 0-based.
 * - Strings returned by the API (names, messages, JSON) belong to the handle (or, for
 *   icetraj_last_error, to the thread) and stay valid until the handle is freed or changed (the
 *   next call on that thread, for icetraj_last_error).
 * - Threads: calls on different handles may run on different threads at once. A handle must not be
 *   used by two threads at once, except that a field may be sampled and advanced through by several
 *   threads at once (icetraj_field_sample, icetraj_batch_advance with distinct batches) as long as
 *   no thread changes it (icetraj_field_set_velocity, icetraj_field_set_density) meanwhile.
 *   icetraj_version, icetraj_last_error and icetraj_set_threads may be called from any thread at
 *   any time. icetraj_run and icetraj_field_sample use OpenMP threads (icetraj_set_threads);
 *   icetraj_batch_advance runs on the calling thread (a host may advance distinct batches on its
 *   own threads).
 * - Output pointers (out, name, json, ...) must not be NULL unless the call says they may be.
 *   A failed call sets *out to NULL.
 * Full reference: docs/api.md.
 */
#ifndef ICETRAJ_H
#define ICETRAJ_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Status, errors, version, threads ------------------------------------------------------- */

typedef enum icetraj_status {
  ICETRAJ_OK = 0,
  ICETRAJ_ERROR_INPUT = 1,    /* a bad argument, array, case file or mesh */
  ICETRAJ_ERROR_IO = 2,       /* a file that cannot be read or written (a full disk, a missing file) */
  ICETRAJ_ERROR_STATE = 3,    /* a call the handle's state does not allow (e.g. a batch of another model) */
  ICETRAJ_ERROR_MEMORY = 4,   /* out of memory */
  ICETRAJ_ERROR_INTERNAL = 5  /* a defect in icetraj: the message says where */
} icetraj_status;

/* The project version, e.g. "0.2.0". */
const char* icetraj_version(void);
/* This thread's message for the last call that did not return ICETRAJ_OK ("" when none failed). */
const char* icetraj_last_error(void);
/* The OpenMP threads that icetraj_run and icetraj_field_sample use, for every thread of the
 * process; 0 (the default): OpenMP's own count (OMP_NUM_THREADS, else every core). Each call sets
 * the count for its own parallel regions and puts the calling thread's setting back after. */
icetraj_status icetraj_set_threads(int threads);

/* ---- Cases and campaigns ----------------------------------------------------------------------- */

typedef struct icetraj_case icetraj_case;
typedef struct icetraj_result icetraj_result;

/* Reads and checks a case file (docs/case_files.md). */
icetraj_status icetraj_case_load(const char* path, icetraj_case** out);
/* A case from YAML text; relative paths in it are taken from base_dir (NULL: the working folder). */
icetraj_status icetraj_case_from_yaml(const char* yaml, const char* base_dir, icetraj_case** out);
/* Sets one key by its case-file path and value text with its unit, as a case file writes it:
 * ("fragment.thickness", "0.3 in"), ("monte_carlo.samples", "5000"), ("release.position",
 * "[-0.3 ft, 0.4 ft, 0]"). The whole case is checked again; on an error the case is unchanged. */
icetraj_status icetraj_case_set(icetraj_case* c, const char* key, const char* value);
/* The resolved case as JSON (SI), the "case" member of summary.json. */
icetraj_status icetraj_case_json(const icetraj_case* c, const char** json);
void icetraj_case_free(icetraj_case* c);

/* Runs the case's trajectory or Monte Carlo campaign. out_dir: where to write the outputs
 * (samples.csv, summary.json, ... as icetraj-batch does); NULL writes nothing. threads: 0 for
 * icetraj_set_threads' value. Results are bit for bit those icetraj-batch writes for the case. */
icetraj_status icetraj_run(const icetraj_case* c, const char* out_dir, int threads, icetraj_result** out);
/* Rows (samples) and columns of the result: the columns of samples.csv, by name (either output
 * may be NULL). */
icetraj_status icetraj_result_size(const icetraj_result* r, int64_t* samples, int* columns);
icetraj_status icetraj_result_column_name(const icetraj_result* r, int column, const char** name);
/* A numeric column of samples.csv ("t", "x", ..., "kinetic_energy", a varied key, a target's 0/1
 * column), n values (n must equal the sample count). "status" gives the ICETRAJ_LANE_* codes. */
icetraj_status icetraj_result_column(const icetraj_result* r, const char* name, double* values, int64_t n);
/* Why a sample failed ("" unless its status is failed): samples.csv's text column "reason". */
icetraj_status icetraj_result_reason(const icetraj_result* r, int64_t sample, const char** reason);
/* A target's hit probability and its 95% Wilson interval (p, low, high may be NULL). */
icetraj_status icetraj_result_probability(const icetraj_result* r, const char* target, double* p, double* low,
                                          double* high);
/* summary.json's content. */
icetraj_status icetraj_result_summary_json(const icetraj_result* r, const char** json);
void icetraj_result_free(icetraj_result* r);

/* ---- Flowfields -------------------------------------------------------------------------------- */

typedef struct icetraj_field icetraj_field;
typedef struct icetraj_field_builder icetraj_field_builder;

/* Uniform air velocity u[3] (m/s). */
icetraj_status icetraj_field_uniform(const double u[3], icetraj_field** out);
/* A CFD file any reader takes (.vtu .vtk .msh .su2 .cgns, Tecplot ASCII). velocity: the field
 * name, or "Ux,Uy,Uz" for three scalars (NULL: "U"). length_scale: metres per file length unit;
 * velocity_scale: m/s per file velocity unit. Walls: the boundaries docs/case_files.md's default
 * rule names. */
icetraj_status icetraj_field_read(const char* path, const char* velocity, double length_scale, double velocity_scale,
                                  icetraj_field** out);

/* A mesh from the host's arrays, given piece by piece (nodes first), each checked as it comes.
 * dimension: 2 (triangles, quads in the x-y plane; z is ignored) or 3. */
icetraj_status icetraj_field_builder_new(int dimension, icetraj_field_builder** out);
/* n nodes, xyz[3 n] in m, finite. Once per builder. */
icetraj_status icetraj_field_builder_nodes(icetraj_field_builder* b, int64_t n, const double* xyz);
/* n cells: VTK cell type ids (5 triangle, 9 quad, 10 tetra, 12 hexahedron, 13 wedge, 14 pyramid),
 * offsets[n + 1] (offsets[0] = 0, cell i's nodes at connectivity[offsets[i] .. offsets[i+1]-1]),
 * connectivity (node indices). */
icetraj_status icetraj_field_builder_cells(icetraj_field_builder* b, int64_t n, const int32_t* types,
                                           const int64_t* offsets, const int64_t* connectivity);
/* A named set of boundary faces (3 lines in 2D; 5 triangles, 9 quads in 3D) given the same way;
 * is_wall: 1 for a wall that fragments strike (status impact, its name in icetraj_batch_event),
 * 0 for an open boundary (far field, symmetry). Hull faces no set names are open. */
icetraj_status icetraj_field_builder_boundary(icetraj_field_builder* b, const char* name, int is_wall, int64_t n,
                                              const int32_t* types, const int64_t* offsets,
                                              const int64_t* connectivity);
/* Node velocity u[3 n] in m/s (required), and optional node density rho[n] in kg/m^3. */
icetraj_status icetraj_field_builder_velocity(icetraj_field_builder* b, int64_t n, const double* u);
icetraj_status icetraj_field_builder_density(icetraj_field_builder* b, int64_t n, const double* rho);
/* Outside the mesh: ICETRAJ_OUTSIDE_STOP (lanes end, status left_domain; the default;
 * freestream may be NULL) or ICETRAJ_OUTSIDE_FREESTREAM (lanes fly on in freestream[3] m/s). */
enum { ICETRAJ_OUTSIDE_STOP = 0, ICETRAJ_OUTSIDE_FREESTREAM = 1 };
icetraj_status icetraj_field_builder_outside(icetraj_field_builder* b, int policy, const double freestream[3]);
/* Checks everything (the messages name the argument and index: a node out of range, an inverted
 * cell, a non-finite value) and builds the locator. The builder can be freed afterwards. */
icetraj_status icetraj_field_build(icetraj_field_builder* b, icetraj_field** out);
void icetraj_field_builder_free(icetraj_field_builder* b);

/* Replaces the node velocity (u[3 n] m/s, n the node count, the host's node order) or density
 * (rho[n] kg/m^3) in place, as a host solver does at each of its time levels: the mesh and its
 * locator are kept, and batches stepped before read the new air from their next step on. A
 * uniform field takes n = 1 (its velocity) and no density. Not while another thread samples or
 * advances through f. */
icetraj_status icetraj_field_set_velocity(icetraj_field* f, int64_t n, const double* u);
icetraj_status icetraj_field_set_density(icetraj_field* f, int64_t n, const double* rho);
/* Node and cell counts (0 for a uniform field), and the boundary names (outputs may be NULL). */
icetraj_status icetraj_field_size(const icetraj_field* f, int64_t* nodes, int64_t* cells, int* boundaries);
icetraj_status icetraj_field_boundary_name(const icetraj_field* f, int boundary, const char** name);
/* Velocity at n points (xyz[3 n] in, finite; uvw[3 n] out, m/s) on OpenMP threads; cell[n] (may
 * be NULL): the host's index of the cell holding each point, -1 where none does. Outside the mesh
 * uvw is NaN (ICETRAJ_OUTSIDE_STOP) or the freestream; behind a wall, NaN. A uniform field gives
 * its velocity and cell -1. */
icetraj_status icetraj_field_sample(const icetraj_field* f, int64_t n, const double* xyz, double* uvw,
                                    int64_t* cell);
void icetraj_field_free(icetraj_field* f);

/* ---- Batches of fragments ---------------------------------------------------------------------- */

typedef struct icetraj_batch icetraj_batch;

typedef enum icetraj_model { ICETRAJ_MODEL_3DOF = 3, ICETRAJ_MODEL_4DOF = 4, ICETRAJ_MODEL_6DOF = 6 } icetraj_model;
typedef enum icetraj_aero {
  ICETRAJ_AERO_FLAT_PLATE_EMPIRICAL = 0, /* 3/4-DOF, thesis eqs 3.58-3.63 */
  ICETRAJ_AERO_FLAT_PLATE_6DOF = 1,      /* 6-DOF six-component plate */
  ICETRAJ_AERO_SPHERE_DRAG = 2,          /* any model: drag only */
  ICETRAJ_AERO_NONE = 3                  /* vacuum */
} icetraj_aero;
/* A lane's fate (samples.csv "status"). */
typedef enum icetraj_lane_status {
  ICETRAJ_LANE_ACTIVE = 0,
  ICETRAJ_LANE_CROSSED = 1,     /* crossed the stop plane */
  ICETRAJ_LANE_IMPACT = 2,      /* struck a wall */
  ICETRAJ_LANE_LEFT_DOMAIN = 3, /* left the mesh (outside: stop) */
  ICETRAJ_LANE_TIMEOUT = 4,     /* reached t_max */
  ICETRAJ_LANE_FAILED = 5       /* its state became non-finite */
} icetraj_lane_status;

/* n lanes (n >= 1) of one model and an aerodynamic model of that model (the plate models:
 * FLAT_PLATE_EMPIRICAL for 3/4-DOF, FLAT_PLATE_6DOF for 6-DOF; SPHERE_DRAG and NONE for any).
 * 3-DOF lanes move in the x-y plane (z and w stay as set). */
icetraj_status icetraj_batch_new(icetraj_model model, icetraj_aero aero, int64_t n, icetraj_batch** out);
/* Integration settings: the RK4 step dt (s), t_max (s), gravity g[3] (m/s^2; NULL: the default),
 * the air density (kg/m^3) where the field gives none. Defaults: 1e-4 s, 5 s, (0, -9.80665, 0),
 * 1.225. Lanes reaching t_max end with status timeout. */
icetraj_status icetraj_batch_set_integration(icetraj_batch* b, double dt, double t_max, const double gravity[3],
                                             double air_density);
/* A stop plane (point[3], normal[3]): a lane that crosses it ends with status crossed. */
icetraj_status icetraj_batch_set_stop_plane(icetraj_batch* b, const double point[3], const double normal[3]);
/* Per-lane parameters by name, n values (n = the lane count): "mass" (kg), "ixx" "iyy" "izz" "ixy"
 * "iyz" "ixz" (kg m^2, body axes; the tensor's entries, products with their minus sign), "area"
 * (m^2), "chord" (m), "damping_x" "damping_y" "damping_z" (N m s), "lift_factor", "drag_factor",
 * "air_density" (kg/m^3; 0: the batch's). They take effect at icetraj_batch_start. Defaults: a
 * 1 kg, 1 m^2 plate of unit inertia. */
icetraj_status icetraj_batch_set_param(icetraj_batch* b, const char* name, int64_t n, const double* values);
/* Mass properties of a plate of the given shape (thesis section 3.3) for every lane: side
 * lengths (m; breadth ignored for a square plate), thickness (m), density (kg/m^3). */
enum { ICETRAJ_SHAPE_SQUARE_PLATE = 0, ICETRAJ_SHAPE_RECTANGULAR_PLATE = 1 };
icetraj_status icetraj_batch_set_plate(icetraj_batch* b, int shape, double length, double breadth, double thickness,
                                       double density);
/* Per-lane state by name, n values: "t" (s), "x" "y" "z" (m), "u" "v" "w" (m/s), 3/4-DOF "delta"
 * (rad) "delta_rate" (rad/s), 6-DOF "q1" "q2" "q3" "q4" (unit quaternion, scalar first) "p" "q"
 * "r" (rad/s, body rates). Setting a state column does not restart a lane; icetraj_batch_start does. */
icetraj_status icetraj_batch_set_state(icetraj_batch* b, const char* name, int64_t n, const double* values);
icetraj_status icetraj_batch_get_state(const icetraj_batch* b, const char* name, int64_t n, double* values);
/* Makes every lane active from the state and time set (status active, event cleared). */
icetraj_status icetraj_batch_start(icetraj_batch* b);
/* Advances every active lane by whole steps of dt while its time t stays within t_end, in field f:
 * a lane steps while t + dt <= t_end + 1e-6 dt (the slack absorbs the round-off that adding dt
 * leaves in t, so that a host step of a whole number of dt gives that many steps; a lane that was
 * behind ends the call within dt of t_end). Calling it once per host step gives the lanes the bits of one
 * call over the whole interval, when the field does not change. Lanes at different times each
 * catch up. On the calling thread. ICETRAJ_ERROR_STATE before icetraj_batch_start. */
icetraj_status icetraj_batch_advance(icetraj_batch* b, const icetraj_field* f, double t_end);
/* Lane statuses (ICETRAJ_LANE_*), n = the lane count (after icetraj_batch_start). */
icetraj_status icetraj_batch_status(const icetraj_batch* b, int64_t n, int32_t* status);
/* Where lane i ended: time t (s), position xyz[3] (m), velocity uvw[3] (m/s), and for an impact
 * the boundary's name (NULL otherwise; the string is the batch's until its next start or advance).
 * Any output pointer may be NULL. ICETRAJ_ERROR_STATE while the lane is active. */
icetraj_status icetraj_batch_event(const icetraj_batch* b, int64_t lane, double* t, double xyz[3], double uvw[3],
                                   const char** boundary);
void icetraj_batch_free(icetraj_batch* b);

#ifdef __cplusplus
}
#endif

#endif /* ICETRAJ_H */
