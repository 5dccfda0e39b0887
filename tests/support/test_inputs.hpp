#pragma once
// Inputs several tests make: an NMEA sentence with its checksum, and the Monaco map with the
// bundled sample drive unpacked.
#include <cstdio>
#include <string>

#include "run_command.hpp"

namespace nav::test {

/// "$" + body + "*hh" + `line_end`, hh the XOR checksum of body.
inline std::string nmeaSentence(const std::string& body, const std::string& line_end = "") {
  unsigned sum = 0;
  for (char c : body) sum ^= static_cast<unsigned char>(c);
  char tail[8];
  std::snprintf(tail, sizeof(tail), "*%02X", sum);
  return "$" + body + tail + line_end;
}

/// Imports the Monaco extract to `map` and unpacks the bundled 30-minute sample to `drive`;
/// false (and the test fails) if either fails.
inline bool monacoMapAndSample(const std::string& map, const std::string& drive) {
  const CommandResult imported = runCommand(navigator() + " import --quiet --osm " +
                                            dataPath("osm/monaco.osm.pbf") + " --out " + map);
  EXPECT_EQ(imported.exit_code, 0) << imported.output;
  const CommandResult unpacked =
      runCommand("gunzip -c " NAV_SOURCE_DIR "/data/sample/monaco_drive.csv.gz > " + drive);
  EXPECT_EQ(unpacked.exit_code, 0) << unpacked.output;
  return imported.exit_code == 0 && unpacked.exit_code == 0;
}

/// Imports the Kubicka extract (the map of the real Kubicka trace) to `map`; false (and the test
/// fails) if it fails.
inline bool kubickaMap(const std::string& map) {
  const CommandResult imported =
      runCommand(navigator() + " import --quiet --osm " +
                 dataPath("kubicka/derived_00000000.osm.pbf") + " --out " + map);
  EXPECT_EQ(imported.exit_code, 0) << imported.output;
  return imported.exit_code == 0;
}

}  // namespace nav::test
