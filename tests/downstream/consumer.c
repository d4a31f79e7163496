/* A C host of the installed icetraj (tests/downstream): built once with `pkg-config icetraj` alone
 * and once through find_package(icetraj)'s icetraj::capi, both strict C99.
 * Usage: consumer_c VERSION   (the version the package must report). Exits 0 when all is well.
 *
 * It throws four fragments in still air without aerodynamics (a vacuum) and advances them in host
 * steps of 0.1 s: RK4 is exact for constant gravity, so each must be where the closed form says,
 * x = u t and y = v t - g t^2 / 2, to round-off. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "icetraj.h"

#define LANES 4

static int fail(const char* what) {
  fprintf(stderr, "consumer_c: %s (last error: \"%s\")\n", what, icetraj_last_error());
  return 1;
}

static int vacuum_throw(void) {
  const double still[3] = {0, 0, 0}, g = 9.80665;
  const double u[LANES] = {10, 20, 30, 40}, v[LANES] = {5, 10, 15, 20};
  double t[LANES], x[LANES], y[LANES];
  icetraj_field* f = NULL;
  icetraj_batch* b = NULL;
  if (icetraj_field_uniform(still, &f) != ICETRAJ_OK) return fail("icetraj_field_uniform");
  if (icetraj_batch_new(ICETRAJ_MODEL_3DOF, ICETRAJ_AERO_NONE, LANES, &b) != ICETRAJ_OK) return fail("icetraj_batch_new");
  if (icetraj_batch_set_state(b, "u", LANES, u) != ICETRAJ_OK || icetraj_batch_set_state(b, "v", LANES, v) != ICETRAJ_OK)
    return fail("icetraj_batch_set_state");
  if (icetraj_batch_start(b) != ICETRAJ_OK) return fail("icetraj_batch_start");
  for (int step = 1; step <= 4; ++step)
    if (icetraj_batch_advance(b, f, 0.1 * step) != ICETRAJ_OK) return fail("icetraj_batch_advance");
  if (icetraj_batch_get_state(b, "t", LANES, t) != ICETRAJ_OK || icetraj_batch_get_state(b, "x", LANES, x) != ICETRAJ_OK ||
      icetraj_batch_get_state(b, "y", LANES, y) != ICETRAJ_OK)
    return fail("icetraj_batch_get_state");
  for (int i = 0; i < LANES; ++i) {
    const double xe = u[i] * t[i], ye = v[i] * t[i] - 0.5 * g * t[i] * t[i];
    if (fabs(t[i] - 0.4) > 1e-9 || fabs(x[i] - xe) > 1e-9 * fabs(xe) || fabs(y[i] - ye) > 1e-9 * fabs(ye)) {
      fprintf(stderr, "consumer_c: lane %d at t = %.17g: (%.17g, %.17g), closed form (%.17g, %.17g)\n", i, t[i], x[i], y[i],
              xe, ye);
      return 1;
    }
  }
  icetraj_batch_free(b);
  icetraj_field_free(f);
  return 0;
}

int main(int argc, char** argv) {
  if (argc != 2) return fail("usage: consumer_c VERSION");
  if (strcmp(icetraj_version(), argv[1]) != 0) return fail("icetraj_version() is not the installed version");
  /* A refused argument comes back as a status and a message naming it, never an abort. */
  if (icetraj_set_threads(-1) != ICETRAJ_ERROR_INPUT) return fail("icetraj_set_threads(-1) was not refused");
  if (strstr(icetraj_last_error(), "threads") == NULL) return fail("the refusal does not name the thread count");
  if (vacuum_throw() != 0) return 1;
  printf("icetraj %s from C: %d fragments stepped in 4 host steps, on the closed form\n", icetraj_version(), LANES);
  return 0;
}
