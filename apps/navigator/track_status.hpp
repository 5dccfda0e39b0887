#pragma once
// TRACK.csv's status columns of the row being written: the compass calibration's state and
// what became of the compass reading and the GPS fix pushed since the previous row (run, live).
#include "nav/core/track_writer.hpp"
#include "nav/fusion/engine.hpp"

namespace nav::cli {

/// Takes the engine's sample statuses; `withheld`: a fix was held back (--gps-outage) since the
/// last row, written when the engine saw none.
inline TrackCsvWriter::Status takeTrackStatus(fusion::Engine& engine, bool withheld) {
  const fusion::Engine::SampleStatus st = engine.takeSampleStatus();
  TrackCsvWriter::Status out;
  out.compass_state = fusion::compassStateName(engine.compassState());
  if (st.compass) out.compass = fusion::compassStatusName(*st.compass);
  if (st.gps) {
    out.gps = fusion::gpsStatusName(*st.gps);
  } else if (withheld) {
    out.gps = "withheld";
  }
  return out;
}

}  // namespace nav::cli
