#pragma once
// navigator run, before the replay: the map, the warm-start state, where the drive starts and
// the magnetic declination there.
#include <memory>
#include <optional>
#include <string>

#include "nav/core/local_frame.hpp"
#include "nav/fusion/engine_state.hpp"
#include "nav/maps/memory_road_network.hpp"
#include "run_options.hpp"

namespace nav::cli {

struct RunSetup {
  /// The road map (read-only; shared by the drives of a batch), null without --map.
  std::shared_ptr<const maps::MemoryRoadNetwork> map;
  std::optional<fusion::EngineState> state;  ///< the state file's, when it could be read
  bool state_writable = true;   ///< false: --state names a file that is not a state file (kept)
  std::optional<LatLon> where;  ///< where the drive starts, when known
  double declination_deg = 0.0;
  std::string declination_note;  ///< where the declination came from
};

/// Loads the map (unless `s.map` holds it already) and the state into `s`, finds the start and the
/// declination (also into opt.engine). Throws InputError when the map does not cover the drive,
/// UsageError for a bad
/// --date.
void prepareRun(RunOptions& opt, RunSetup& s);

}  // namespace nav::cli
