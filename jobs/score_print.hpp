#pragma once
#include <string>
// The score lines `run` and `eval` print (docs/INTERFACES.md, "Scores"), one wording for both.
#include <nlohmann/json.hpp>

#include "nav/core/track_score.hpp"

namespace nav::cli {

/// "<indent><what>: RMS .., median .., 95th pct .., max .. <unit> (n samples)".
/// One error figure's line; over no samples "WHAT: not scored (NOT_SCORED)" instead.
void printErrorStats(const char* indent, const char* what, const ErrorStats& s, const char* unit,
                     const std::string& not_scored = {});
/// "<indent>gps outage A-B s: .. m driven, end error .. m (.. % of distance), worst .. m".
void printOutageDrift(const char* indent, const OutageDrift& d);
/// "<indent><what> within 1/2/3 sd: .. / .. / .. % (n samples)"; nothing without samples.
void printConsistency(const char* indent, const char* what, const Consistency& c);

/// The track scores as JSON members: heading_error_deg, position_error_m (rms, median, p95,
/// max, count), heading_consistency, position_consistency (within_1sd.. , count), outages,
/// position_truth_rows.
nlohmann::json trackScoresJson(const TrackScorer& s);

}  // namespace nav::cli
