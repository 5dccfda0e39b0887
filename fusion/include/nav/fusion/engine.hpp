#pragma once
/// @file engine.hpp
/// The position engine's push API: gyro, compass, speed/odometer and GPS samples go in, in any
/// interleaving, with timestamps; the current estimate comes out. The file replay of
/// `navigator run` and any live use go through this one class.
///
/// Real-time rules: no member function throws; none allocates once the first matcher epoch has
/// run (tests/fusion/no_allocation_test.cpp counts: none in an hour on Monaco); each push is
/// O(1). A sample that is NaN, out of range, out of order or stale is counted and skipped.
/// Time: the gyro's timestamps are the engine's clock. Samples of the other sensors may
/// arrive a little out of order against it (EngineConfig::max_disorder_s, max_gps_age_s); a
/// gap or a backwards step of the gyro's clock is a time jump: counted in
/// EngineCounters::time_jumps, the uncertainty widened, the timers and the map matcher
/// restarted, and the drive goes on.
/// Thread-safety: none inside; the class is not thread-safe. One thread pushes and reads; to
/// show the estimate on another thread, copy the Estimate out (a small value type) on the
/// pushing thread and hand it over under the caller's own lock. Engines on different threads
/// may share one const RoadNetwork (its queries do not modify it).

#include <cstddef>
#include <optional>

#include "nav/core/local_frame.hpp"
#include "nav/core/plausibility.hpp"
#include "nav/core/samples.hpp"
#include "nav/fusion/engine_state.hpp"
#include "nav/fusion/heading_filter.hpp"
#include "nav/fusion/map_aid.hpp"
#include "nav/fusion/motion_history.hpp"
#include "nav/fusion/position_filter.hpp"
#include "nav/gps/fix_quality.hpp"

namespace nav::fusion {

struct EngineConfig {
  HeadingFilterConfig heading;
  PositionFilterConfig position;
  gps::FixQualityConfig gps_quality;
  PlausibilityLimits limits;
  double gyro_sign = 1.0;              ///< -1 flips a gyro that is positive turning left
  double stationary_speed_mps = 0.05;  ///< below this the car stands: zero-rate updates
  double speed_timeout_s = 1.0;        ///< a speed older than this is not trusted for standstill
  /// A longer gap between gyro samples is a time jump: nothing is integrated over it, the
  /// heading and position widen by what the car could have done in it, the timers restart.
  double max_time_jump_s = 5.0;
  /// Small disorder tolerated between sensors: a gyro sample up to this much older than the
  /// newest is skipped (counted out of order); further back the clock jumped (see above). A
  /// compass or speed sample older than the newest gyro by more than this is stale: skipped.
  double max_disorder_s = 0.5;
  /// A GPS fix older than the newest gyro sample by more than this is stale. Within it (receivers
  /// deliver fixes late) the fix is compared with where the car was at the fix's time and the
  /// course with its heading then.
  double max_gps_age_s = 1.5;
  double jump_turn_rate_dps = 10.0;  ///< heading widening per second of a jump while moving
  double jump_max_heading_sd_deg = 90.0;
  bool use_gps_course = true;
  bool use_gps_speed = true;  ///< GPS speed calibrates the odometer scale
  MapAidConfig map;           ///< with a map: matching and feedback
  /// The engine estimates the gyro scale error too (the 7th state, eq. 4's e): many turns in
  /// one direction (roundabouts, hairpins, ramps) otherwise leave the heading wrong and the
  /// filter overconfident. The bare HeadingFilter keeps the paper's six states by default.
  /// The bias may wander as an automotive MEMS gyro's does with temperature (about 0.05 deg/s
  /// over a drive), five times the bare filter's default; a better gyro can say so in the
  /// config file (gyro_bias_walk_dps_sqrt_s).
  EngineConfig() {
    heading.estimate_gyro_scale = true;
    heading.gyro_bias_walk_dps_sqrt_s = 1e-3;
  }
};

/// What the engine counted: accepted and skipped samples by sensor and reason.
struct EngineCounters {
  std::size_t gyro = 0, gyro_invalid = 0, gyro_out_of_order = 0;
  std::size_t time_jumps = 0;  ///< forward gaps over max_time_jump_s and clock resets backwards
  std::size_t compass = 0, compass_invalid = 0;
  std::size_t speed = 0, speed_invalid = 0;
  std::size_t odometer = 0, odometer_invalid = 0;
  std::size_t gps = 0, gps_invalid = 0;
  std::size_t stale = 0;  ///< compass, speed, odometer or GPS samples too old for the clock
  std::size_t skipped() const {
    return gyro_invalid + gyro_out_of_order + compass_invalid + speed_invalid + odometer_invalid +
           gps_invalid + stale;
  }
};

class Engine {
 public:
  /// `map` (optional, must outlive the engine): the road network to match to and feed back from.
  /// With a map the engine works in the map's frame.
  explicit Engine(const EngineConfig& cfg = {}, const maps::RoadNetwork* map = nullptr);

  void pushGyro(const GyroSample& s);
  void pushCompass(const CompassSample& s);
  void pushSpeed(const SpeedSample& s);
  void pushOdometer(const OdometerSample& s);
  void pushGps(const GpsFix& f);

  /// Initial position (and heading, if known) before any GPS, e.g. `--start` or a warm start.
  void setStart(const LatLon& p, double sd_m, std::optional<double> heading_deg,
                double heading_sd_deg);
  /// Declination to use from now on (true = magnetic + declination), degrees east.
  void setDeclinationDeg(double d) { heading_.setDeclinationDeg(d); }

  /// The calibration, position and heading to save for the next drive.
  EngineState saveState() const;
  /// Starts from a saved state (warm start): calibration, and the last position and heading
  /// with the uncertainty of a car that may have been moved a little.
  void restoreState(const EngineState& s);

  /// The current estimate (position NaN until known).
  Estimate estimate() const;
  /// The local frame, once a position is known.
  const std::optional<LocalFrame>& frame() const { return frame_; }
  const HeadingFilter& headingFilter() const { return heading_; }
  const PositionFilter& positionFilter() const { return position_; }
  const EngineCounters& counters() const { return counters_; }
  const EngineConfig& config() const { return cfg_; }
  /// The map aid (null without a map).
  const MapAid* mapAid() const { return map_aid_ ? &*map_aid_ : nullptr; }
  /// Total distance driven so far by the odometry (scaled), metres.
  double distanceM() const { return distance_m_; }

 private:
  bool stationary(double t) const;
  /// True (and counted) when a non-gyro sample is older than the clock by more than `max_age_s`.
  bool stale(double time_s, double max_age_s);
  /// A jump of the clock by `gap_s` (negative: backwards, length unknown).
  void onTimeJump(double gap_s);
  void ensureFrame(const LatLon& p);

  EngineConfig cfg_;
  HeadingFilter heading_;
  PositionFilter position_;
  std::optional<LocalFrame> frame_;
  std::optional<MapAid> map_aid_;
  MotionHistory history_;  ///< for GPS fixes that arrive late
  EngineCounters counters_;
  double last_gyro_time_s_ = 0.0;
  bool have_gyro_ = false;
  double speed_mps_ = 0.0;
  double speed_time_s_ = -1e300;
  bool reverse_ = false;
  bool have_odometer_ = false;
  double last_odometer_m_ = 0.0;
  double pending_odometer_m_ = 0.0;
  double distance_m_ = 0.0;
  PositionSource source_ = PositionSource::kNone;
};

}  // namespace nav::fusion
