#pragma once
/// @file nmea_writer.hpp
/// NMEA 0183 RMC and GGA sentences of an estimate, so that other programs can read the engine
/// as if it were a GPS receiver (`navigator live --nmea-out`).

#include <string>

#include "nav/core/samples.hpp"

namespace nav::gps {

/// Appends "$GPRMC,...*hh\r\n$GPGGA,...*hh\r\n" for `e` to `out`. `time_utc_s` is seconds since
/// 1970 (UTC) of the estimate. Writes nothing when the estimate has no position. Status "A",
/// GGA quality 1 when the position came from GPS, 6 (dead reckoning) otherwise; GGA's HDOP
/// field carries pos_sd_m / 5 (a UERE of 5 m), so readers that weigh by HDOP see the estimate's
/// uncertainty.
void appendNmeaOfEstimate(const Estimate& e, double time_utc_s, std::string& out);

}  // namespace nav::gps
