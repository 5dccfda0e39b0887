#include "nav/core/drive_log_samples.hpp"

namespace nav {
namespace {
double orNaN(const DriveLogRow& row, DriveColumn c) { return row.has(c) ? row.value(c) : kNaN; }
bool reverseOf(const DriveLogRow& row, bool reverse_state) {
  return row.has(DriveColumn::kReverse) ? row.value(DriveColumn::kReverse) != 0.0 : reverse_state;
}
}  // namespace

std::optional<GyroSample> gyroFromRow(const DriveLogRow& row) {
  if (!row.has(DriveColumn::kYawRate)) return std::nullopt;
  return GyroSample{row.time_s(), row.value(DriveColumn::kYawRate)};
}

std::optional<CompassSample> compassFromRow(const DriveLogRow& row) {
  if (!row.has(DriveColumn::kMagX)) return std::nullopt;
  return CompassSample{row.time_s(), row.value(DriveColumn::kMagX), row.value(DriveColumn::kMagY)};
}

std::optional<SpeedSample> speedFromRow(const DriveLogRow& row, bool reverse_state) {
  if (!row.has(DriveColumn::kSpeed)) return std::nullopt;
  return SpeedSample{row.time_s(), row.value(DriveColumn::kSpeed), reverseOf(row, reverse_state)};
}

std::optional<OdometerSample> odometerFromRow(const DriveLogRow& row, bool reverse_state) {
  if (!row.has(DriveColumn::kOdometer)) return std::nullopt;
  return OdometerSample{row.time_s(), row.value(DriveColumn::kOdometer),
                        reverseOf(row, reverse_state)};
}

GpsFix gpsFixFromRow(const DriveLogRow& row) {
  GpsFix f;
  f.time_s = row.time_s();
  f.lat_deg = orNaN(row, DriveColumn::kGpsLat);
  f.lon_deg = orNaN(row, DriveColumn::kGpsLon);
  f.hdop = orNaN(row, DriveColumn::kGpsHdop);
  f.acc_m = orNaN(row, DriveColumn::kGpsAcc);
  f.speed_mps = orNaN(row, DriveColumn::kGpsSpeed);
  f.course_deg = orNaN(row, DriveColumn::kGpsCourse);
  f.alt_m = orNaN(row, DriveColumn::kGpsAlt);
  return f;
}

std::optional<GpsFix> gpsFromRow(const DriveLogRow& row) {
  if (!row.has(DriveColumn::kGpsLat)) return std::nullopt;
  return gpsFixFromRow(row);
}

}  // namespace nav
