#pragma once
/// @file engine_state.hpp
/// The engine's warm-start state: calibration (gyro bias and scale error, compass offsets and
/// semi-axes, odometer scale) and the last position and heading, saved at the end of a drive and
/// read at the start of the next, as a car does after a night in the garage with no GPS. A small
/// `key = value` text file, written atomically.

#include <optional>
#include <ostream>
#include <string>

namespace nav::fusion {

struct EngineState {
  double gyro_bias_dps = 0.0;
  bool compass_calibrated = false;
  double mag_off_x = 0.0, mag_off_y = 0.0, mag_amp_x = 0.0, mag_amp_y = 0.0;
  double odo_scale = 1.0;
  /// e of eq. 4, Omega_o = (1 + e) Omega_i + b (optional key: older files lack it; version 1
  /// files held the scale correction k ~ -e and are converted on reading).
  double gyro_scale_error = 0.0;
  bool has_position = false;
  double lat_deg = 0.0, lon_deg = 0.0;
  bool has_heading = false;
  double heading_deg = 0.0;
};

/// Reads a state file. nullopt (with `why` set) for a missing or corrupt file, or one with a
/// value out of its range (the key is named): the caller then starts cold, with a warning;
/// never a failure.
std::optional<EngineState> readEngineState(const std::string& path, std::string& why);
/// Writes the state's text. Throws std::runtime_error, writing nothing, if a value is not
/// finite: a non-finite state is never saved.
void writeEngineState(std::ostream& out, const EngineState& s);
/// Writes the state file atomically, readable by its owner only (0600). Throws nav::InputError
/// if the file cannot be written, std::runtime_error as above.
void writeEngineState(const std::string& path, const EngineState& s);
/// The first value of `s` that is not finite, by its key; empty when all are (the position and
/// heading count only when the state has them).
std::string nonFiniteField(const EngineState& s);
/// Whether a state may be written to `path`: nothing is there, or a state file (of either
/// version). A file of anything else is the user's, kept.
bool mayReplaceStateFile(const std::string& path);

}  // namespace nav::fusion
