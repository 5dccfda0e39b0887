#pragma once
// navigator run, after the replay: the summary (text or JSON) from the engine's Diagnostics and
// the scores, and the warnings a wrong sign convention earns.
#include <nlohmann/json.hpp>
#include <string>

#include "nav/core/track_score.hpp"
#include "nav/fusion/diagnostics.hpp"
#include "run_options.hpp"
#include "run_replay.hpp"
#include "run_setup.hpp"

namespace nav::cli {

/// Warns once (stderr) when the sign checks find the gyro's or the compass's convention wrong,
/// naming the flag that fixes it.
class SignWarnings {
 public:
  void check(const fusion::Diagnostics& d, const RunOptions& opt);
  /// At the end of the drive: the compass and the gyro disagree and nothing told which is wrong.
  void finish(const fusion::Diagnostics& d);

 private:
  bool gyro_warned_ = false;
  bool compass_warned_ = false;
};

/// Everything the summary reports.
struct RunReport {
  const RunOptions& options;
  const RunSetup& setup;
  const ReplayResult& replay;
  const TrackScorer& scores;
  std::size_t track_rows = 0;
  fusion::Diagnostics diagnostics;
  Estimate final_estimate;
};

/// The summary as text on stdout.
void printRunSummary(const RunReport& r);
/// The summary as one JSON object on stdout.
void printRunSummaryJson(const RunReport& r);
/// The object printRunSummaryJson prints (also the report's counters).
nlohmann::json runSummaryJson(const RunReport& r);

}  // namespace nav::cli
