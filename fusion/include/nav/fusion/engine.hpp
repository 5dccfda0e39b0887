#pragma once
/// @file engine.hpp
/// The position engine's push API: gyro, compass, speed/odometer and GPS samples go in, in any
/// interleaving, with timestamps; the current estimate comes out. The file replay of
/// `navigator run` and any live use go through this one class.
///
/// Inside, one coupled EKF (nav_filter.hpp) over the heading states of Hoshino et al., the
/// position, the odometer scale and the GPS receiver's correlated error; the aids decide what
/// to fuse: the compass (compass_aid.hpp), GPS (gps_aid.hpp), the heading from the GPS motion
/// (heading_alignment.hpp), the standstill (standstill.hpp) and, with a map, the matched road
/// (map_aid.hpp and its feedback aids). Sign checks (sign_check.hpp) watch the gyro and
/// compass conventions against the GPS motion.
///
/// Frame: positions are kept in a conformal plane (LocalFrame: the map's, else one re-centred
/// on the car every FrameConfig::recentre_distance_m). The filter's heading is the grid
/// heading, the direction of motion in that plane, so that dead reckoning, GPS positions and
/// road bearings need no conversion; true directions meet it through the plane's meridian
/// convergence where the car is (the compass's declination, the GPS course, the estimate's
/// heading) and distances through the plane's scale. No result depends on how wide the map is.
///
/// Real-time rules: no member function throws; none allocates once the first matcher epoch has
/// run (tests/fusion/no_allocation_test.cpp counts); each push is O(1). A sample that is NaN,
/// out of range, out of order or stale is counted and skipped.
/// Time: the gyro's timestamps are the engine's clock. Samples of the other sensors may arrive
/// a little out of order against it (TimeConfig::max_disorder_s, GpsConfig::max_age_s); a gap
/// or a backwards step of the gyro's clock is a time jump: counted, the uncertainty widened,
/// the timers and the map matcher restarted, and the drive goes on.
/// Thread-safety: none inside; the class is not thread-safe. One thread pushes and reads; to
/// show the estimate on another thread, copy the Estimate out (a small value type) on the
/// pushing thread and hand it over under the caller's own lock. Engines on different threads
/// may share one const RoadNetwork (its queries do not modify it).

#include <cstddef>
#include <optional>
#include <vector>

#include "nav/core/local_frame.hpp"
#include "nav/core/samples.hpp"
#include "nav/fusion/aid_decision.hpp"
#include "nav/fusion/diagnostics.hpp"
#include "nav/fusion/distance_source.hpp"
#include "nav/fusion/engine_config.hpp"
#include "nav/fusion/engine_state.hpp"
#include "nav/fusion/frame_keeper.hpp"
#include "nav/fusion/gyro_clock.hpp"
#include "nav/fusion/measurement_status.hpp"
#include "nav/fusion/motion_history.hpp"
#include "nav/fusion/step_recorder.hpp"

namespace nav::fusion {

class Engine {
 public:
  /// `map` (optional, must outlive the engine): the road network to match to and feed back from.
  /// With a map the engine works in the map's frame.
  explicit Engine(const EngineConfig& cfg = {}, const maps::RoadNetwork* map = nullptr);

  void pushGyro(const GyroSample& s);
  void pushCompass(const CompassSample& s);
  void pushSpeed(const SpeedSample& s);
  void pushOdometer(const OdometerSample& s);
  void pushGps(const GpsFix& raw);
  /// The gyro is silent at `time_s` while other sensors speak (a drive-log row without a yaw
  /// rate). Once no gyro sample has come for 1.5 of its usual intervals, the engine bridges the
  /// gap: it moves its clock to `time_s` with the turn unknown (no turn integrated, the heading
  /// widened by TimeConfig::jump_turn_rate_dps per second), so that the compass, the GPS course
  /// and the map steer the heading and the odometer still moves the car, until the gyro speaks
  /// again. Returns true while bridging (an estimate is due for this instant).
  bool bridgeGyroGap(double time_s);

  /// For an input that has no gyro at all (a GPS receiver alone, a drive log without
  /// yaw_rate_dps): moves the clock to `time_s` with the turn unknown, as a bridged gap does,
  /// before that instant's samples are pushed; afterSamplesWithoutGyro() then closes the step
  /// (the map epoch sees the instant's fix). Returns false for a sample out of order (older
  /// than the clock by up to TimeConfig::max_disorder_s; push nothing for it). Do not mix with
  /// pushGyro().
  bool predictWithoutGyro(double time_s);
  void afterSamplesWithoutGyro(double time_s);

  /// Initial position (and heading, if known) before any GPS, e.g. `--start`; the sds default
  /// to StartConfig's.
  void setStart(const LatLon& p, std::optional<double> heading_deg);
  /// Declination to use from now on (true = magnetic + declination), degrees east.
  void setDeclinationDeg(double d);

  /// The calibration, position and heading to save for the next drive.
  EngineState saveState() const;
  /// Starts from a saved state (warm start): calibration, and the last position and heading
  /// with the uncertainty of a car that may have been moved a little (StartConfig).
  void restoreState(const EngineState& s);

  /// The current estimate (position NaN until known).
  Estimate estimate() const;
  /// Everything counted and decided so far.
  Diagnostics diagnostics() const;

  /// What became of the compass readings and GPS fixes pushed since the last call (the last of
  /// each; empty when none came), for TRACK.csv's status columns. Clears them.
  struct SampleStatus {
    std::optional<MeasurementStatus> compass, gps;
  };
  SampleStatus takeSampleStatus() {
    const SampleStatus s = sample_status_;
    sample_status_ = {};
    return s;
  }
  /// The compass calibration's lifecycle state now.
  CompassCalibrationState compassState() const;
  /// The local frame, once a position is known.
  const std::optional<LocalFrame>& frame() const { return frames_.frame(); }
  const EngineConfig& config() const { return cfg_; }
  /// The filter (read-only: for tests and the smoother).
  const NavFilter& filter() const { return filter_; }
  /// The map's newest and fixed-lag matches (unmatched without a map): for route output.
  const mapmatch::OnlineMatch& lastMatch() const;
  const mapmatch::OnlineMatch& laggedMatch() const;
  /// Matcher epochs run so far (0 without a map).
  std::size_t matcherEpochs() const { return map_aid_ ? map_aid_->counters().epochs : 0; }
  /// Observes every filter step (null: none). Must outlive the engine or be reset.
  void setRecorder(StepRecorder* r) { recorder_ = r; }
  /// Where the GPS consensus keeps its verdicts with hindsight (fix_consensus.hpp), for a replay
  /// that applies them from the start; null: nowhere. finishDrive() flushes the last ones.
  void setFixHindsightLog(std::vector<FixVerdictSpan>* log) { gps_.setHindsightLog(log); }
  /// Applies verdicts with hindsight (an earlier pass's log) instead of the consensus's; they
  /// must outlive the engine.
  void setFixHindsight(const std::vector<FixVerdictSpan>* spans) { gps_.setHindsight(spans); }
  /// The drive ended: the consensus's last verdicts to the hindsight log.
  void finishDrive() { gps_.finishConsensus(); }
  /// The position dead-reckoned from the gyro (or the GPS course) and the distance sensor
  /// along the filter's heading, never corrected by a fix (any origin; shifted with the
  /// frame), and the distance driven: what the GPS consensus compares the fixes with.
  EastNorth deadReckoned() const { return {travel_.dead_reckoned.x(), travel_.dead_reckoned.y()}; }

 private:
  /// A sample older than the clock by more than `max_age_s`: counted stale.
  bool stale(double time_s, double max_age_s);
  /// The clock jumped by `gap_s` from `was_at_s`: the uncertainty widened by what the car could
  /// have done in the gap, every timer restarted.
  void onTimeJump(double gap_s, double was_at_s);
  /// Without a map, a frame re-centred on the car once it is far from the origin.
  void maybeRecentre();
  /// The frame's convergence and scale where the car is, looked up again once it has moved
  /// FrameConfig::grid_update_distance_m (or `force`); the heading turned with the convergence's
  /// change and the compass told the new declination in the grid.
  void updateGrid(bool force);
  /// A true direction (the GPS course, a start heading) as a grid heading here, radians.
  double gridFromTrueRad(double true_rad) const { return frames_.gridFromTrueRad(true_rad); }
  /// The distance of the step of `dt_s` ending at `time_s` (distance_source.hpp).
  double takeDistance(double time_s, double dt_s) {
    return distance_.take(time_s, dt_s, filter_.state()(kOdoScale));
  }
  void integrateGyro(double time_s, double dt_s, double rate_rad_s);
  void afterMotion(double time_s, const MotionStep& step);
  /// One prediction over `step` (the smoother's recorder told), then afterMotion.
  void predictStep(double time_s, const MotionStep& step);
  /// A step with the turn unknown (a bridged gyro gap, an input without a gyro).
  void predictTurnUnknown(double time_s, double dt);
  /// After a step's measurements: the map epoch, the motion history, the frame's re-centring.
  void afterMeasurements(double time_s);
  void feedMap(double time_s);
  void applyMapEpoch(const MapEpoch& epoch);
  /// What applying a decision did: the filter's verdict on a proposal (singular when there was
  /// none) and the measurement's fate.
  struct Applied {
    UpdateResult result;
    MeasurementStatus status = MeasurementStatus::kNotInitialized;
  };
  /// The one place an aid's decision changes the filter (aid_decision.hpp): refuse, start
  /// states, fuse the proposal (its measurement, gate and movable states), or widen and fuse
  /// it again; `status` keeps the record. With `verdict` (what the last decision of this
  /// measurement did), `d` is the aid's follow-up on that verdict: it replaces the verdict's
  /// outcome instead of counting as one more measurement (nothing after it keeps the verdict).
  template <int M>
  Applied apply(AidStatus& status, double time_s, const AidDecision<M>& d,
                const Applied* verdict = nullptr) {
    Applied a;
    a.status = d.status;
    switch (d.action) {
      case AidAction::kNone:
        if (d.status == MeasurementStatus::kNotInitialized) return verdict ? *verdict : a;
        if (verdict) {
          status.relabel(d.status);
          a.result = verdict->result;
        } else {
          status.noteDecided(time_s, d.status);
        }
        return a;
      case AidAction::kRefuse:
        status.noteDecided(time_s, d.status);
        return a;
      case AidAction::kStart:
        filter_.start(*d.start);
        if (verdict) {
          status.relabel(MeasurementStatus::kInitialized);
        } else {
          status.noteStarted(time_s);
        }
        a.status = MeasurementStatus::kInitialized;
        return a;
      case AidAction::kWiden:
        filter_.widen(d.widening);
        status.noteWidened();
        break;
      case AidAction::kFuse:
        break;
    }
    const Proposal<M>& p = *d.proposal;
    a.result = filter_.apply(p.measurement, p.gate_chi2, p.movable);
    a.status = statusOf(a.result);
    status.noteUpdate(time_s, p, a.result);
    return a;
  }
  /// apply() for a map aid: a fused correction is told to the map (MapAid::noteCorrection).
  template <int M>
  Applied applyMap(AidStatus& status, double time_s, const AidDecision<M>& d,
                   const Applied* verdict = nullptr);
  void alignFromGps(double time_s, const EastNorth& fix, double sigma_m);
  void startFromAlignment(const AlignmentSolution& sol);
  void fuseGpsMotionAndCourse(const GpsFix& f, double turned_since_rad, bool position_rejected);
  void noteHeadingStart(double time_s, HeadingOrigin origin);
  /// The position of a fix at `fix` (local frame), its consensus judged: fused, refused, or the
  /// start of the position again.
  MeasurementStatus fusePosition(const GpsFix& f, const EastNorth& fix, const gps::FixSigma& sigma);

  EngineConfig cfg_;
  NavFilter filter_;
  GyroClock clock_;
  DistanceSource distance_;
  FrameKeeper frames_;
  CompassAid compass_;
  GpsAid gps_;
  HeadingAlignment alignment_;
  AidStatus alignment_status_;  ///< the heading from the GPS motion (alignFromGps)
  SignCheck sign_check_;
  StandstillDetector standstill_;
  std::optional<MapAid> map_aid_;
  MotionHistory history_;  ///< for GPS fixes that arrive late
  SampleStatus sample_status_;
  EngineCounters counters_;
  StepRecorder* recorder_ = nullptr;
  PositionSource source_ = PositionSource::kNone;
  double corrected_at_s_ = 0.0;    ///< when GPS or the map last moved the position
  bool restart_position_ = false;  ///< the next trusted fix starts the position again
  /// Who steers the heading, and what first gave it when.
  struct HeadingProvenance {
    HeadingSource source = HeadingSource::kNone;
    HeadingOrigin origin = HeadingOrigin::kNone;
    std::optional<double> started_s;
    std::size_t restarts_from_motion = 0;
  } heading_;
  /// The distance driven and the path dead-reckoned along the filter's heading.
  struct Travel {
    double distance_m = 0.0;                                  ///< by the scaled odometry
    double last_step_m = 0.0;                                 ///< true distance of the last step
    Eigen::Vector2d dead_reckoned = Eigen::Vector2d::Zero();  ///< deadReckoned(); any origin
  } travel_;
};

}  // namespace nav::fusion
