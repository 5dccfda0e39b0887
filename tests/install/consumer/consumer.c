/* The C ABI from an installed navigator, compiled as C99: create (the magnetic models must be
 * found in the prefix), drive 60 s east, read the estimate. */
#include <math.h>
#include <stdio.h>

#include <navigator/navigator.h>

int main(void) {
  nav_engine* h = nav_engine_create(NULL, NULL);
  if (!h) {
    fprintf(stderr, "consumer_c: %s\n", nav_last_error(NULL));
    return 2;
  }
  if (nav_set_start(h, 48.1, 11.5, 90.0) != NAV_OK) return 1;
  for (int i = 1; i <= 600; ++i) {
    nav_push_gyro(h, 0.1 * i, 0.0);
    nav_push_speed(h, 0.1 * i, 10.0, 0);
  }
  nav_estimate e;
  if (nav_get_estimate(h, &e) != NAV_OK) return 1;
  printf("libnavigator %s (ABI %d): %.6f,%.6f heading %.1f\n", nav_version(), nav_abi_version(),
         e.lat_deg, e.lon_deg, e.heading_deg);
  nav_engine_destroy(h);
  return e.lon_deg > 11.5 + 0.007 ? 0 : 1;
}
