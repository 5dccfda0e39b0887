#include "score_print.hpp"

#include <cstdio>

namespace nav::cli {

void printErrorStats(const char* indent, const char* what, const ErrorStats& s, const char* unit,
                     const std::string& not_scored) {
  if (s.count == 0) {
    std::printf("%s%s: not scored (%s)\n", indent, what,
                not_scored.empty() ? "no samples" : not_scored.c_str());
    return;
  }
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

void printConsistency(const char* indent, const char* what, const Consistency& c) {
  if (c.count == 0) return;
  std::printf("%s%s within 1/2/3 sd: %.1f / %.1f / %.1f %% (%zu samples)\n", indent, what,
              100.0 * c.fraction(1), 100.0 * c.fraction(2), 100.0 * c.fraction(3), c.count);
}

namespace {
/// The figures, or null over no samples (a figure over nothing is no figure).
nlohmann::json statsJson(const ErrorStats& s) {
  if (s.count == 0) return nullptr;
  return {{"rms", s.rms}, {"median", s.median}, {"p95", s.p95}, {"max", s.max}, {"count", s.count}};
}

nlohmann::json consistencyJson(const Consistency& c) {
  return {{"within_1sd", c.fraction(1)},
          {"within_2sd", c.fraction(2)},
          {"within_3sd", c.fraction(3)},
          {"count", c.count}};
}
}  // namespace

nlohmann::json trackScoresJson(const TrackScorer& s) {
  nlohmann::json outages = nlohmann::json::array();
  for (const OutageDrift& d : s.outages()) {
    outages.push_back({{"start_s", d.start_s},
                       {"end_s", d.end_s},
                       {"distance_m", d.distance_m},
                       {"end_error_m", d.end_error_m},
                       {"drift_fraction", d.driftFraction()},
                       {"worst_error_m", d.worst_error_m}});
  }
  nlohmann::json not_scored = nlohmann::json::object();
  if (const std::string h = s.headingNotScored(); !h.empty()) not_scored["heading_error_deg"] = h;
  if (const std::string p = s.positionNotScored(); !p.empty()) not_scored["position_error_m"] = p;
  return {{"heading_error_deg", statsJson(s.heading())},
          {"position_error_m", statsJson(s.position())},
          {"not_scored", not_scored},
          {"position_truth_rows", s.positionTruths()},
          {"heading_consistency", consistencyJson(s.headingConsistency())},
          {"position_consistency", consistencyJson(s.positionConsistency())},
          {"outages", outages}};
}

}  // namespace nav::cli
