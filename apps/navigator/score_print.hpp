#pragma once
// The score lines `run` and `eval` print (docs/INTERFACES.md, "Scores"), one wording for both.
#include "nav/core/track_score.hpp"

namespace nav::cli {

/// "<indent><what>: RMS .., median .., 95th pct .., max .. <unit> (n samples)".
void printErrorStats(const char* indent, const char* what, const ErrorStats& s, const char* unit);
/// "<indent>gps outage A-B s: .. m driven, end error .. m (.. % of distance), worst .. m".
void printOutageDrift(const char* indent, const OutageDrift& d);

}  // namespace nav::cli
