#pragma once
/// @file drive_faults.hpp
/// Named faults applied to a recorded drive log, row by row, reproducibly from a seed: what a
/// receiver, a speed sensor, a gyro or a compass really do wrong (`navigator perturb`, the fault
/// matrix). Times are seconds from the log's first row; offsets in metres are applied along the
/// ellipsoid (GeographicLib's geodesic), at a bearing drawn from the seed unless given. The
/// truth columns are never touched.
///
/// The faults (docs/INTERFACES.md, `navigator perturb`):
///   first-fix:DURATION_S,OFFSET_M[,BEARING_DEG]   the fixes of the first seconds moved
///   jump:START_S,DURATION_S,OFFSET_M[,BEARING_DEG] the fixes of a window moved
///   multipath:START_S,DURATION_S,SD_M,TAU_S        a correlated (Gauss-Markov) error per axis
///   outage:A:B                                     no fix with A <= t < B
///   speed-stuck:A:B                                speed 0 and the odometer frozen
///   speed-zero-in-gps                              every fix's speed and course 0.00 (gpsbabel)
///   gyro-scale:E                                   the yaw rate times 1 + E
///   gyro-bias-step:T,DPS                           the yaw rate plus DPS from T on
///   compass-burst:T,DURATION_S,UT[,BEARING_DEG]    a disturbance added to the compass
///   compass-cold[:UT[,BEARING_DEG]]                a body magnetization added throughout
///                                                  (default 30 % of the first reading)
///   acc-optimistic:FACTOR                          the stated accuracy and HDOP over FACTOR

#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "nav/core/drive_log.hpp"

namespace nav::sim {

enum class DriveFaultKind : std::uint8_t {
  kFirstFix,
  kJump,
  kMultipath,
  kOutage,
  kSpeedStuck,
  kSpeedZeroInGps,
  kGyroScale,
  kGyroBiasStep,
  kCompassBurst,
  kCompassCold,
  kAccOptimistic,
};

/// One parsed fault: its kind, its numbers as written, its text.
struct DriveFault {
  DriveFaultKind kind{};
  std::vector<double> values;
  std::string text;
};

/// Parses "NAME[:V,V,...]" (outage and speed-stuck take "A:B"). Throws std::invalid_argument
/// with a message that says what is wrong and what the fault takes.
DriveFault parseDriveFault(const std::string& text);

/// The help text's list of faults, one per line.
const char* driveFaultHelp();

/// The columns a fault writes that the log may lack (speed-zero-in-gps adds the GPS speed and
/// course).
std::vector<DriveColumn> columnsAddedBy(const DriveFault& f);

/// Applies the faults to rows in time order. One per drive; the same seed and rows give the
/// same output.
class DrivePerturber {
 public:
  DrivePerturber(std::vector<DriveFault> faults, std::uint64_t seed);

  /// Changes `row` in place (time in the log's own clock).
  void apply(DriveLogRow& row);

  /// How many rows each fault changed, in the order given.
  const std::vector<std::size_t>& changedRows() const { return changed_; }
  /// Faults that found nothing to change in the whole log (acc-optimistic without an accuracy
  /// or HDOP column, say): their texts.
  std::vector<std::string> faultsWithoutEffect() const;

 private:
  struct State {
    double bearing_rad = 0.0;            ///< the drawn (or given) direction of an offset
    double amount = 0.0;                 ///< OFFSET_M or UT
    double east_m = 0.0, north_m = 0.0;  ///< a multipath error now
    double last_s = 0.0;
    bool started = false;
    double frozen_odometer_m = 0.0;
    bool frozen = false;
  };
  bool applyOne(const DriveFault& f, State& s, DriveLogRow& row, double t_rel);
  bool applyToFix(const DriveFault& f, State& s, DriveLogRow& row, double t_rel);
  bool applySpeedStuck(const DriveFault& f, State& s, DriveLogRow& row, double t_rel);
  bool applyToGyro(const DriveFault& f, DriveLogRow& row, double t_rel);
  bool applyToCompass(const DriveFault& f, State& s, DriveLogRow& row, double t_rel);
  double uniform();
  double gaussian();

  std::vector<DriveFault> faults_;
  std::vector<State> states_;
  std::vector<std::size_t> changed_;
  std::mt19937_64 rng_;
  bool have_t0_ = false;
  double t0_ = 0.0;
};

}  // namespace nav::sim
