#pragma once
/// @file drive_log_samples.hpp
/// Sensor samples carried by one drive-log row. Each returns nullopt when the row has no
/// sample of that kind.

#include <optional>

#include "nav/core/drive_log.hpp"
#include "nav/core/samples.hpp"

namespace nav {

std::optional<GyroSample> gyroFromRow(const DriveLogRow& row);
std::optional<CompassSample> compassFromRow(const DriveLogRow& row);
/// Speed sample; `reverse` from the row's reverse cell, else `reverse_state` (the last seen).
std::optional<SpeedSample> speedFromRow(const DriveLogRow& row, bool reverse_state);
std::optional<OdometerSample> odometerFromRow(const DriveLogRow& row, bool reverse_state);
/// The fix with its optional quality, speed, course and altitude (NaN where absent).
GpsFix gpsFixFromRow(const DriveLogRow& row);
std::optional<GpsFix> gpsFromRow(const DriveLogRow& row);

}  // namespace nav
