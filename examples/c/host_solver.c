/*
 * A toy time-stepping "solver" that embeds icetraj through its C API (icetraj.h, docs/api.md):
 * it owns its mesh (a box of hexahedra it makes itself), changes its air every time step, and
 * advances a batch of ice fragments with it, one call per step of its own.
 *
 * The air is the same at every node but gusts in time, u(t) = 20 + 5 sin(40 t) m/s along x, held
 * over each host step (the host writes its new solution at the start of a step). The fragments are
 * spheres of drag only, without gravity, so that each step has a closed form the host checks
 * icetraj against: with k = rho Cd S / (2 m) and w = v - u the speed relative to the air,
 *   w' = w / (1 + k |w| h),   x' = x + u h + sign(w) ln(1 + k |w| h) / k.
 * Exits 0 when icetraj's fragments agree with it to 1e-9 (relative), 1 otherwise.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "icetraj.h"

#define NX 20
#define NY 4
#define NZ 4
#define LANES 8

/* Stops the program with icetraj's message when a call fails. */
static void check(icetraj_status s, const char* what) {
  if (s != ICETRAJ_OK) {
    fprintf(stderr, "host_solver: %s failed (status %d): %s\n", what, (int)s, icetraj_last_error());
    exit(2);
  }
}

static int64_t node(int i, int j, int k) { return i + (NX + 1) * (j + (NY + 1) * k); }

/* The host's mesh: a 10 m x 2 m x 2 m box of NX x NY x NZ hexahedra (VTK node order). */
static icetraj_field* make_field(double u0) {
  static double xyz[3 * (NX + 1) * (NY + 1) * (NZ + 1)], uvw[3 * (NX + 1) * (NY + 1) * (NZ + 1)];
  static int32_t types[NX * NY * NZ];
  static int64_t offsets[NX * NY * NZ + 1], conn[8 * NX * NY * NZ];
  int64_t n = 0, c = 0;
  for (int k = 0; k <= NZ; ++k)
    for (int j = 0; j <= NY; ++j)
      for (int i = 0; i <= NX; ++i, ++n) {
        xyz[3 * n] = 10.0 * i / NX, xyz[3 * n + 1] = 2.0 * j / NY, xyz[3 * n + 2] = 2.0 * k / NZ;
        uvw[3 * n] = u0, uvw[3 * n + 1] = 0, uvw[3 * n + 2] = 0;
      }
  offsets[0] = 0;
  for (int k = 0; k < NZ; ++k)
    for (int j = 0; j < NY; ++j)
      for (int i = 0; i < NX; ++i, ++c) {
        const int64_t v[8] = {node(i, j, k),         node(i + 1, j, k),         node(i + 1, j + 1, k),
                              node(i, j + 1, k),     node(i, j, k + 1),         node(i + 1, j, k + 1),
                              node(i + 1, j + 1, k + 1), node(i, j + 1, k + 1)};
        types[c] = 12;
        for (int a = 0; a < 8; ++a) conn[8 * c + a] = v[a];
        offsets[c + 1] = 8 * (c + 1);
      }
  icetraj_field_builder* b = NULL;
  icetraj_field* f = NULL;
  check(icetraj_field_builder_new(3, &b), "icetraj_field_builder_new");
  check(icetraj_field_builder_nodes(b, n, xyz), "icetraj_field_builder_nodes");
  check(icetraj_field_builder_cells(b, c, types, offsets, conn), "icetraj_field_builder_cells");
  check(icetraj_field_builder_velocity(b, n, uvw), "icetraj_field_builder_velocity");
  check(icetraj_field_build(b, &f), "icetraj_field_build");
  icetraj_field_builder_free(b);
  return f;
}

static double gust(double t) { return 20.0 + 5.0 * sin(40.0 * t); }

int main(void) {
  const double rho = 1.225, cd = 1.0, h = 2e-3; /* the host's step: 20 of icetraj's */
  const int64_t nodes = (NX + 1) * (NY + 1) * (NZ + 1);
  static double uvw[3 * (NX + 1) * (NY + 1) * (NZ + 1)];
  double mass[LANES], area[LANES], y[LANES], z[LANES], x_exact[LANES], v_exact[LANES];
  printf("icetraj %s through its C API\n", icetraj_version());
  icetraj_field* f = make_field(gust(0));
  icetraj_batch* b = NULL;
  check(icetraj_batch_new(ICETRAJ_MODEL_3DOF, ICETRAJ_AERO_SPHERE_DRAG, LANES, &b), "icetraj_batch_new");
  const double no_gravity[3] = {0, 0, 0};
  check(icetraj_batch_set_integration(b, 1e-4, 10.0, no_gravity, rho), "icetraj_batch_set_integration");
  for (int i = 0; i < LANES; ++i) {
    mass[i] = 1e-3 * (1 + i), area[i] = 1e-3, y[i] = 0.2 + 0.2 * i, z[i] = 0;
    x_exact[i] = 0.5, v_exact[i] = 0;
  }
  check(icetraj_batch_set_param(b, "mass", LANES, mass), "set mass");
  check(icetraj_batch_set_param(b, "area", LANES, area), "set area");
  check(icetraj_batch_set_state(b, "x", LANES, x_exact), "set x");
  check(icetraj_batch_set_state(b, "y", LANES, y), "set y");
  check(icetraj_batch_set_state(b, "z", LANES, z), "set z");
  check(icetraj_batch_start(b), "icetraj_batch_start");
  double worst = 0;
  for (int step = 0; step < 150; ++step) {
    const double t = step * h, u = gust(t);
    /* the host's new solution, written into its own arrays and handed over in place */
    for (int64_t p = 0; p < nodes; ++p) uvw[3 * p] = u, uvw[3 * p + 1] = 0, uvw[3 * p + 2] = 0;
    check(icetraj_field_set_velocity(f, nodes, uvw), "icetraj_field_set_velocity");
    check(icetraj_batch_advance(b, f, t + h), "icetraj_batch_advance");
    double x[LANES], v[LANES];
    check(icetraj_batch_get_state(b, "x", LANES, x), "get x");
    check(icetraj_batch_get_state(b, "u", LANES, v), "get u");
    for (int i = 0; i < LANES; ++i) {
      const double k = 0.5 * rho * cd * area[i] / mass[i], w = v_exact[i] - u, kw = k * fabs(w) * h;
      x_exact[i] += u * h + (w < 0 ? -1 : 1) * log1p(kw) / k;
      v_exact[i] = u + w / (1 + kw);
      const double err = fmax(fabs(x[i] - x_exact[i]) / fabs(x_exact[i]), fabs(v[i] - v_exact[i]) / u);
      worst = fmax(worst, err);
    }
    if (step % 50 == 49)
      printf("t = %.3f s: air %.3f m/s, fragment 0 at x = %.6f m, %.6f m/s (closed form %.6f m, %.6f m/s)\n", t + h, u,
             x[0], v[0], x_exact[0], v_exact[0]);
  }
  int32_t status[LANES];
  check(icetraj_batch_status(b, LANES, status), "icetraj_batch_status");
  int active = 0;
  for (int i = 0; i < LANES; ++i) active += status[i] == ICETRAJ_LANE_ACTIVE;
  icetraj_batch_free(b);
  icetraj_field_free(f);
  printf("largest relative difference from the closed form: %.3g; %d of %d fragments in flight\n", worst, active, LANES);
  return worst < 1e-9 && active == LANES ? 0 : 1;
}
