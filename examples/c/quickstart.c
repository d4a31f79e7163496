/* The README's C example (ctest capi_quickstart_c runs it from the source folder). */
#include <stdio.h>

#include "icetraj.h"

#define CHECK(call)                                     \
  if ((call) != ICETRAJ_OK) {                           \
    fprintf(stderr, "%s\n", icetraj_last_error());      \
    return 1;                                           \
  }

int main(void) {
  /* A case file, a key set as the file would write it, the campaign in memory. */
  icetraj_case* c;
  icetraj_result* r;
  double p, low, high;
  CHECK(icetraj_case_load("cases/uniform_2d_square_mc.yaml", &c));
  CHECK(icetraj_case_set(c, "monte_carlo.samples", "2000"));
  CHECK(icetraj_run(c, NULL, 0, &r)); /* NULL: nothing written */
  CHECK(icetraj_result_probability(r, "engine_inlet", &p, &low, &high));
  printf("P(engine_inlet) = %.4f, 95%% interval [%.4f, %.4f]\n", p, low, high);
  icetraj_result_free(r);
  icetraj_case_free(c);

  /* Four plates stepped with a host whose air changes at each of its 1 ms steps. */
  icetraj_field* air;
  icetraj_batch* b;
  const double u0[3] = {50, 0, 0}; /* m/s */
  const double delta[4] = {0.2, 0.6, 1.0, 1.4}; /* rad */
  double x[4], y[4];
  CHECK(icetraj_field_uniform(u0, &air));
  CHECK(icetraj_batch_new(ICETRAJ_MODEL_3DOF, ICETRAJ_AERO_FLAT_PLATE_EMPIRICAL, 4, &b));
  CHECK(icetraj_batch_set_plate(b, ICETRAJ_SHAPE_SQUARE_PLATE, 0.05, 0, 0.005, 917)); /* m, kg/m^3 */
  CHECK(icetraj_batch_set_state(b, "delta", 4, delta));
  CHECK(icetraj_batch_start(b));
  for (int step = 1; step <= 100; ++step) {
    const double u[3] = {50 + 0.1 * step, 0, 0}; /* the host's new air */
    CHECK(icetraj_field_set_velocity(air, 1, u));
    CHECK(icetraj_batch_advance(b, air, step * 1e-3)); /* to the host's time, s */
  }
  CHECK(icetraj_batch_get_state(b, "x", 4, x));
  CHECK(icetraj_batch_get_state(b, "y", 4, y));
  for (int i = 0; i < 4; ++i) printf("plate %d at (%.3f, %.3f) m after 0.1 s\n", i, x[i], y[i]);
  icetraj_batch_free(b);
  icetraj_field_free(air);
  return 0;
}
