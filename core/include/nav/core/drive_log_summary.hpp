#pragma once
/// @file drive_log_summary.hpp
/// What `navigator inspect` says of a drive log: sensors, rates, duration, gaps, anomalies.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "nav/core/drive_log.hpp"

namespace nav {

/// The sensors a drive log can carry, each keyed by the column that marks its samples.
enum class DriveSensor : std::size_t { kGyro, kCompass, kSpeed, kOdometer, kGps, kTruth, kCount };
inline constexpr std::size_t kDriveSensorCount = static_cast<std::size_t>(DriveSensor::kCount);

/// Human name of a sensor ("gyro", "compass", ...).
const char* driveSensorName(DriveSensor s);

/// A stretch with no sample of one sensor.
struct SampleGap {
  double start_s = 0.0;  ///< time of the last sample before the gap
  double length_s = 0.0;
};

struct SensorStats {
  std::size_t count = 0;
  double first_s = 0.0;
  double last_s = 0.0;
  std::size_t gaps = 0;  ///< gaps longer than the gap threshold
  double longest_gap_s = 0.0;
  std::vector<SampleGap> first_gaps;  ///< the first few gaps, for the report
  /// Mean rate in Hz: (count - 1) / (last - first); 0 with fewer than two samples.
  double meanRateHz() const;
};

/// Implausible but well-formed measurements (counted, not fatal).
struct AnomalyCounts {
  std::size_t yaw_rate = 0;      ///< |yaw rate| above 300 deg/s
  std::size_t compass = 0;       ///< both axes exactly zero
  std::size_t speed = 0;         ///< negative or above 100 m/s
  std::size_t odometer = 0;      ///< decreasing
  std::size_t reverse = 0;       ///< neither 0 nor 1
  std::size_t gps = 0;           ///< outside [-90,90]x[-180,180], at 0,0, or bad HDOP/accuracy
  std::size_t time_repeats = 0;  ///< rows with the same time_s as the row before (allowed)
  std::size_t total() const { return yaw_rate + compass + speed + odometer + reverse + gps; }
};

/// Accumulates a summary row by row; O(1) memory in the drive's length.
class DriveLogSummary {
 public:
  explicit DriveLogSummary(double gap_threshold_s = 1.0) : gap_threshold_s_(gap_threshold_s) {}
  void add(const DriveLogRow& row);

  std::size_t rows() const { return rows_; }
  double durationS() const { return rows_ > 1 ? last_s_ - first_s_ : 0.0; }
  double firstTimeS() const { return first_s_; }
  const SensorStats& sensor(DriveSensor s) const { return sensors_[static_cast<std::size_t>(s)]; }
  const AnomalyCounts& anomalies() const { return anomalies_; }
  double gapThresholdS() const { return gap_threshold_s_; }

 private:
  void addSample(DriveSensor s, double t);
  /// The gyro, speed, odometer and reverse columns of a row.
  void addMotionSensors(const DriveLogRow& row, double t);
  double gap_threshold_s_;
  std::size_t rows_ = 0;
  double first_s_ = 0.0;
  double last_s_ = 0.0;
  double last_odometer_m_ = 0.0;
  bool have_odometer_ = false;
  std::array<SensorStats, kDriveSensorCount> sensors_{};
  AnomalyCounts anomalies_;
};

}  // namespace nav
