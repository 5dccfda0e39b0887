#include "nav/core/drive_log_summary.hpp"

#include <algorithm>
#include <cmath>

#include "nav/core/drive_log_samples.hpp"
#include "nav/core/plausibility.hpp"

namespace nav {
namespace {
constexpr std::size_t kGapsKept = 5;
}  // namespace

const char* driveSensorName(DriveSensor s) {
  switch (s) {
    case DriveSensor::kGyro:
      return "gyro";
    case DriveSensor::kCompass:
      return "compass";
    case DriveSensor::kSpeed:
      return "speed";
    case DriveSensor::kOdometer:
      return "odometer";
    case DriveSensor::kGps:
      return "gps";
    case DriveSensor::kTruth:
      return "truth";
    case DriveSensor::kCount:
      break;
  }
  return "?";
}

double SensorStats::meanRateHz() const {
  return count > 1 && last_s > first_s ? static_cast<double>(count - 1) / (last_s - first_s) : 0.0;
}

void DriveLogSummary::addSample(DriveSensor s, double t) {
  SensorStats& st = sensors_[static_cast<std::size_t>(s)];
  if (st.count == 0) {
    st.first_s = t;
  } else {
    const double gap = t - st.last_s;
    if (gap >
        gap_threshold_s_ * (1.0 + 1e-9) + 1e-9) {  // fixes at exactly the threshold are no gap
      ++st.gaps;
      st.longest_gap_s = std::max(st.longest_gap_s, gap);
      if (st.first_gaps.size() < kGapsKept) st.first_gaps.push_back({st.last_s, gap});
    }
  }
  st.last_s = t;
  ++st.count;
}

void DriveLogSummary::add(const DriveLogRow& row) {
  const double t = row.time_s();
  if (rows_ == 0) first_s_ = t;
  if (rows_ > 0 && t == last_s_) ++anomalies_.time_repeats;
  last_s_ = t;
  ++rows_;
  addMotionSensors(row, t);
  if (row.has(DriveColumn::kMagX)) {
    addSample(DriveSensor::kCompass, t);
    const CompassSample c{t, row.value(DriveColumn::kMagX), row.value(DriveColumn::kMagY)};
    if (checkCompass(c) != SampleCheck::kOk) ++anomalies_.compass;
  }
  if (row.has(DriveColumn::kGpsLat)) {
    addSample(DriveSensor::kGps, t);
    if (checkGpsFix(gpsFixFromRow(row)) != SampleCheck::kOk) ++anomalies_.gps;
  }
  if (row.has(DriveColumn::kTrueLat) || row.has(DriveColumn::kTrueHeading)) {
    addSample(DriveSensor::kTruth, t);
  }
}

void DriveLogSummary::addMotionSensors(const DriveLogRow& row, double t) {
  if (auto w = row.get(DriveColumn::kYawRate)) {
    addSample(DriveSensor::kGyro, t);
    if (checkGyro({t, *w}) != SampleCheck::kOk) ++anomalies_.yaw_rate;
  }
  if (auto v = row.get(DriveColumn::kSpeed)) {
    addSample(DriveSensor::kSpeed, t);
    if (checkSpeed({t, *v, false}) != SampleCheck::kOk) ++anomalies_.speed;
  }
  if (auto d = row.get(DriveColumn::kOdometer)) {
    addSample(DriveSensor::kOdometer, t);
    if (have_odometer_ && *d < last_odometer_m_) ++anomalies_.odometer;
    last_odometer_m_ = *d;
    have_odometer_ = true;
  }
  if (auto r = row.get(DriveColumn::kReverse)) {
    if (*r != 0.0 && *r != 1.0) ++anomalies_.reverse;
  }
}

}  // namespace nav
