#include "score_print.hpp"

#include <cstdio>

namespace nav::cli {

void printErrorStats(const char* indent, const char* what, const ErrorStats& s, const char* unit) {
  std::printf("%s%s: RMS %.3f, median %.3f, 95th pct %.3f, max %.3f %s (%zu samples)\n", indent,
              what, s.rms, s.median, s.p95, s.max, unit, s.count);
}

void printOutageDrift(const char* indent, const OutageDrift& d) {
  std::printf(
      "%sgps outage %.1f-%.1f s: %.1f m driven, end error %.2f m (%.2f %% of distance), worst "
      "%.2f m\n",
      indent, d.start_s, d.end_s, d.distance_m, d.end_error_m, 100.0 * d.driftFraction(),
      d.worst_error_m);
}

}  // namespace nav::cli
