/* icetraj.h compiles as C99 on its own (tests/capi/CMakeLists.txt: -std=c99 -pedantic -Werror), and
 * a C program links the C API: prints "icetraj <version>". */
#include <stdio.h>

#include "icetraj.h"

int main(void) {
  icetraj_field* f = NULL;
  const double u[3] = {1, 0, 0};
  if (icetraj_field_uniform(u, &f) != ICETRAJ_OK) return 1;
  icetraj_field_free(f);
  printf("icetraj %s\n", icetraj_version());
  return 0;
}
