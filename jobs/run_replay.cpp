#include "run_replay.hpp"

#include <cmath>
#include <iostream>
#include <optional>

#include "interrupt.hpp"
#include "nav/core/angles.hpp"
#include "nav/core/drive_log.hpp"
#include "nav/core/drive_log_samples.hpp"
#include "nav/core/plausibility.hpp"
#include "nav/fusion/rts_smoother.hpp"
#include "progress.hpp"
#include "run_summary.hpp"

namespace nav::cli {
namespace {

/// The estimate of a smoothed state, with the forward estimate's other fields. The state's
/// heading is a grid heading of `frame`: true by the convergence at the smoothed position (at
/// the forward one's while the position is unknown).
Estimate smoothedEstimate(const Estimate& forward, const fusion::SmoothedState& s,
                          const LocalFrame& frame) {
  using namespace fusion;
  Estimate e = forward;
  if (s.heading_known) {
    const double convergence =
        s.position_known ? frame.distortionAt({s.x(kEast), s.x(kNorth)}).convergence_rad : 0.0;
    e.heading_deg = wrap360Deg(radToDeg(s.x(kTheta) + convergence));
    e.heading_sd_deg = radToDeg(s.heading_sd_rad);
  }
  if (s.position_known && std::isfinite(forward.lat_deg)) {
    const LatLon p = frame.reverse({s.x(kEast), s.x(kNorth)});
    e.lat_deg = p.lat_deg;
    e.lon_deg = p.lon_deg;
    e.pos_sd_m = s.position_sd_m;
  }
  e.gyro_bias_dps = radToDeg(s.x(kGyroBias));
  e.gyro_scale = s.x(kGyroScale);
  e.mag_off_x = s.x(kMagOffX);
  e.mag_off_y = s.x(kMagOffY);
  e.mag_amp_x = s.x(kMagAmpX);
  e.mag_amp_y = s.x(kMagAmpY);
  if (forward.odo_scale > 0.0) e.speed_mps = forward.speed_mps / forward.odo_scale * s.x(kOdoScale);
  e.odo_scale = s.x(kOdoScale);
  return e;
}

class Replay {
 public:
  Replay(const RunOptions& opt, fusion::DriveSession& session, TrackSink& sink)
      : opt_(opt),
        session_(session),
        engine_(session.engine()),
        sink_(sink),
        smoother_(opt.engine.process()) {
    if (opt.smooth) engine_.setRecorder(&smoother_);
  }
  ~Replay() { engine_.setRecorder(nullptr); }
  ReplayResult run();

 private:
  /// The row through the session (which knows how to step with and without a gyro); the
  /// fix kept for the exports.
  void pushRow(const DriveLogRow& row);
  ReplayRow rowOut(const DriveLogRow& row, bool gyro) const;
  void flushSmoothed();
  /// A finished row: to the sink (or the smoother's buffer), after the rows that waited for the
  /// first position.
  void emit(const ReplayRow& out);
  void deliver(const ReplayRow& out);
  /// The rows before the first position, given the position the dead-reckoned path puts them
  /// at back from `first` (the first row with one): what the car drove before its first
  /// trusted fix, when the fixes before were refused.
  void backfill(const ReplayRow& first);

  const RunOptions& opt_;
  fusion::DriveSession& session_;
  fusion::Engine& engine_;
  TrackSink& sink_;
  fusion::RtsSmoother smoother_;
  SignWarnings warnings_;
  ReplayResult result_;
  std::vector<ReplayRow> buffered_;  ///< --smooth: the rows, until the backward pass
  bool awaiting_position_ = false;   ///< the log has fixes and none has given a position yet
  std::vector<ReplayRow> before_position_;
};

/// At most this many rows wait for the first position (then they go as they are).
constexpr std::size_t kMaxRowsBeforePosition = 1u << 18;

ReplayResult Replay::run() {
  DriveLogReader reader(LineInput(opt_.drive_read_path, opt_.drive_path));
  if (!reader.unknownColumns().empty()) {
    std::cerr << "navigator run: " << opt_.drive_path << ": ignoring unknown columns:";
    for (const auto& c : reader.unknownColumns()) std::cerr << ' ' << c;
    std::cerr << '\n';
  }
  // A log without yaw_rate_dps: every row a step with the turn unknown, a TRACK row per fix;
  // without speed and odometer columns the fixes' speed moves the car.
  session_.setInputs(
      {reader.hasColumn(DriveColumn::kYawRate),
       reader.hasColumn(DriveColumn::kSpeed) || reader.hasColumn(DriveColumn::kOdometer)});
  awaiting_position_ = reader.hasColumn(DriveColumn::kGpsLat) && !opt_.gps_off && !opt_.causal;
  Progress progress("navigator run", opt_.quiet);
  DriveLogRow row;
  while (reader.next(row)) {
    if (result_.rows++ == 0) result_.first_s = row.time_s();
    result_.last_s = row.time_s();
    if ((result_.rows & 0xFFFF) == 0) {
      if (interrupted()) {
        result_.interrupted = true;
        return result_;
      }
      progress.update(static_cast<double>(reader.bytesRead()) /
                      static_cast<double>(std::max<std::uint64_t>(reader.fileSize(), 1)));
    }
    pushRow(row);
    if ((result_.rows & 0x3F) == 0) warnings_.check(engine_.diagnostics(), opt_);
  }
  progress.done();
  warnings_.check(engine_.diagnostics(), opt_);
  warnings_.finish(engine_.diagnostics());
  result_.gps_withheld = session_.counts().fixes_withheld;
  for (const ReplayRow& r : before_position_) deliver(r);  // a position never came
  before_position_.clear();
  if (opt_.smooth) flushSmoothed();
  return result_;
}

void Replay::pushRow(const DriveLogRow& row) {
  const bool track_row = session_.pushRow(row);
  if (auto f = gpsFromRow(row);
      f && !gpsWithheld(opt_, f->time_s) && checkGpsFix(*f) == SampleCheck::kOk) {
    sink_.exported().addFix(f->time_s, {f->lat_deg, f->lon_deg});
  }
  emit(rowOut(row, track_row));
}

void Replay::emit(const ReplayRow& out) {
  if (awaiting_position_) {
    if (!std::isfinite(out.estimate.lat_deg) && before_position_.size() < kMaxRowsBeforePosition) {
      before_position_.push_back(out);
      return;
    }
    awaiting_position_ = false;
    if (std::isfinite(out.estimate.lat_deg)) backfill(out);
    for (const ReplayRow& r : before_position_) deliver(r);
    before_position_.clear();
  }
  deliver(out);
}

void Replay::deliver(const ReplayRow& out) {
  if (opt_.smooth) {
    buffered_.push_back(out);
  } else {
    sink_.add(out);
  }
}

void Replay::backfill(const ReplayRow& first) {
  if (!engine_.frame()) return;
  const LocalFrame& frame = *engine_.frame();
  const EastNorth at = frame.forward({first.estimate.lat_deg, first.estimate.lon_deg});
  for (ReplayRow& r : before_position_) {
    // Only rows whose heading was known: before it the path has no direction.
    if (!std::isfinite(r.estimate.heading_deg)) continue;
    const double de = first.dead_reckoned.east_m - r.dead_reckoned.east_m;
    const double dn = first.dead_reckoned.north_m - r.dead_reckoned.north_m;
    const LatLon p = frame.reverse({at.east_m - de, at.north_m - dn});
    r.estimate.lat_deg = p.lat_deg;
    r.estimate.lon_deg = p.lon_deg;
    // The first position's uncertainty and the path's: the heading's sd (and a percent for the
    // distance sensor's scale) over the distance back.
    const double back_m = std::hypot(de, dn);
    r.estimate.pos_sd_m =
        first.estimate.pos_sd_m + back_m * (degToRad(r.estimate.heading_sd_deg) + 0.01);
    r.estimate.source = PositionSource::kDeadReckoning;
    r.frame_origin = frame.origin();
    ++result_.backfilled_rows;
  }
}

ReplayRow Replay::rowOut(const DriveLogRow& row, bool gyro) const {
  ReplayRow r;
  r.estimate = engine_.estimate();
  r.time_s = row.time_s();
  r.gyro = gyro;
  r.step = smoother_.steps();
  r.dead_reckoned = engine_.deadReckoned();
  if (engine_.frame()) r.frame_origin = engine_.frame()->origin();
  if (row.has(DriveColumn::kTrueHeading)) r.true_heading_deg = row.value(DriveColumn::kTrueHeading);
  if (row.has(DriveColumn::kTrueLat)) {
    r.true_position = {row.value(DriveColumn::kTrueLat), row.value(DriveColumn::kTrueLon)};
  }
  if (row.has(DriveColumn::kSpeed)) r.speed_mps = row.value(DriveColumn::kSpeed);
  if (gyro) r.status = session_.takeRowStatus();
  return r;
}

void Replay::flushSmoothed() {
  smoother_.finish(engine_.filter());
  const std::vector<fusion::SmoothedState> smoothed = smoother_.smooth();
  result_.smoothed_steps = smoothed.size();
  std::optional<LocalFrame> frame;
  for (ReplayRow& r : buffered_) {
    if (r.step > 0 && r.step <= smoothed.size()) {
      if (!frame || frame->origin().lat_deg != r.frame_origin.lat_deg ||
          frame->origin().lon_deg != r.frame_origin.lon_deg) {
        frame.emplace(r.frame_origin);  // once per frame (the drive's, or each re-centring)
      }
      r.estimate = smoothedEstimate(r.estimate, smoothed[r.step - 1], *frame);
    }
    sink_.add(r);
  }
  buffered_.clear();
}

}  // namespace

bool gpsWithheld(const RunOptions& o, double t) {
  if (o.gps_off) return true;
  for (const auto& [a, b] : o.gps_outages) {
    if (t >= a && t < b) return true;
  }
  return false;
}

TrackSink::TrackSink(const RunOptions& opt, std::ostream& out)
    : writer_(out),
      scorer_({opt.score_after_s, opt.min_speed_mps, opt.consistency_after_s, opt.gps_outages}),
      exported_(opt.gps_outages),
      exporting_(opt.geojson_path || opt.gpx_path) {}

void TrackSink::add(const ReplayRow& r) {
  const Estimate& e = r.estimate;
  const double t = r.time_s;
  if (std::isfinite(r.speed_mps)) scorer_.addSpeed(t, r.speed_mps);
  if (r.gyro) {
    writer_.write(e, r.status);
    ++track_rows_;
    if (exporting_) exported_.addTrack(t, e);
  }
  if (std::isfinite(r.true_heading_deg)) {
    scorer_.addHeading(t, e.heading_deg, e.heading_sd_deg, r.true_heading_deg);
  }
  if (std::isfinite(r.true_position.lat_deg)) {
    scorer_.addPosition(t, {e.lat_deg, e.lon_deg}, e.pos_sd_m, r.true_position);
  }
}

fusion::DriveSessionSettings driveSessionSettings(const RunOptions& o) {
  fusion::DriveSessionSettings s;
  s.compass_axes = o.compass_axes;
  s.declination_deg = o.engine.declination_deg;  // prepareRun's, from where the drive starts
  s.keep_route = o.map_path && (o.route_out || o.geojson_path);
  s.gps_off = o.gps_off;
  s.gps_outages = o.gps_outages;
  return s;
}

ReplayResult replayDrive(const RunOptions& opt, fusion::DriveSession& session, TrackSink& sink) {
  Replay replay(opt, session, sink);
  return replay.run();
}

}  // namespace nav::cli
