#pragma once
// navigator run, the replay: every row of the drive log pushed through the engine, the track
// rows written (or, with --smooth, smoothed first), scored against the log's truth and kept for
// the exports.
#include <optional>
#include <ostream>
#include <vector>

#include "nav/core/samples.hpp"
#include "nav/core/track_score.hpp"
#include "nav/core/track_writer.hpp"
#include "nav/fusion/drive_session.hpp"
#include "nav/fusion/engine.hpp"
#include "nav/mapmatch/route_output.hpp"
#include "run_options.hpp"
#include "track_export.hpp"

namespace nav::cli {

/// GPS fixes at `time_s` are withheld by --gps off or a --gps-outage.
bool gpsWithheld(const RunOptions& o, double time_s);

/// One row of the replay as the sink sees it.
struct ReplayRow {
  Estimate estimate;
  double time_s = 0.0;   ///< the log row's time
  bool gyro = false;     ///< a gyro sample: a TRACK row
  std::size_t step = 0;  ///< engine steps recorded so far (the smoother's)
  LatLon frame_origin;   ///< the engine's frame then (positions are relative to it)
  double true_heading_deg = kNaN;
  LatLon true_position{kNaN, kNaN};
  double speed_mps = kNaN;        ///< the speed sensor's reading in this row
  TrackCsvWriter::Status status;  ///< TRACK.csv's status columns (for written rows)
  EastNorth dead_reckoned;        ///< the engine's dead-reckoned path then (Engine::deadReckoned)
};

/// Where the rows go: the track file, the scores and the exports.
class TrackSink {
 public:
  TrackSink(const RunOptions& opt, std::ostream& out);
  void add(const ReplayRow& r);
  const TrackScorer& scorer() const { return scorer_; }
  TrackExport& exported() { return exported_; }
  std::size_t trackRows() const { return track_rows_; }

 private:
  TrackCsvWriter writer_;
  TrackScorer scorer_;
  TrackExport exported_;
  bool exporting_ = false;
  std::size_t track_rows_ = 0;
};

struct ReplayResult {
  std::size_t rows = 0;
  std::size_t gps_withheld = 0;
  double first_s = 0.0, last_s = 0.0;
  bool interrupted = false;
  std::size_t smoothed_steps = 0;  ///< steps the backward pass smoothed (0 without --smooth)
  /// GPS fixes whose verdict the forward pass revised with hindsight (then this is the replay
  /// that applied the revised verdicts from the start); 0: one pass.
  std::size_t revised_fixes = 0;
  std::size_t backfilled_rows =
      0;  ///< rows before the first position given one (dead reckoned back)
};

/// The drive session's settings of a run (after prepareRun: the declination is known).
fusion::DriveSessionSettings driveSessionSettings(const RunOptions& o);

/// Replays the drive log of `opt` through `session` into `sink`.
ReplayResult replayDrive(const RunOptions& opt, fusion::DriveSession& session, TrackSink& sink);

}  // namespace nav::cli
