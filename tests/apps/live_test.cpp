// navigator live: gpsd (gpsfake replaying a real drive's NMEA on loopback), NMEA streams on
// standard input, the car's sensors as a stream, SIGINT as the normal end.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "run_command.hpp"
#include "test_inputs.hpp"

namespace nav::test {
namespace {

const std::string kNmea = dataPath("kubicka/00000000.nmea");

std::size_t lineCount(const std::string& path) {
  const std::string text = readFile(path);
  std::size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

std::string sentence(const std::string& body) { return nmeaSentence(body, "\r\n"); }

/// 600 GGA epochs without a fix before midnight (a receiver acquiring while live connects).
std::string epochsWithoutAFix() {
  std::string out;
  for (int i = 0; i < 600; ++i) {
    const int t = 86400 - 600 + i;
    char body[64];
    std::snprintf(body, sizeof(body), "GNGGA,%02d%02d%02d.00,,,,,0,00,99.9,,M,,M,,", t / 3600,
                  t % 3600 / 60, t % 60);
    out += sentence(body);
  }
  return out;
}

/// A matched route (osm_node_id,piece) as ground-truth pairs (from_node_id,to_node_id).
std::string routeAsPairs(const std::string& route_csv) {
  std::istringstream in(readFile(route_csv));
  std::string line, out = "from_node_id,to_node_id\n", prev_node, prev_piece;
  std::getline(in, line);
  while (std::getline(in, line)) {
    const auto comma = line.find(',');
    const std::string node = line.substr(0, comma), piece = line.substr(comma + 1);
    if (!prev_node.empty() && piece == prev_piece) out += prev_node + "," + node + "\n";
    prev_node = node;
    prev_piece = piece;
  }
  return out;
}

class Live : public ::testing::Test {
 protected:
  void SetUp() override {
    map_ = dir_.file("k.gpkg");
    ASSERT_EQ(runCommand(nav_ + " import --quiet --osm " +
                         dataPath("kubicka/derived_00000000.osm.pbf") + " --out " + map_)
                  .exit_code,
              0);
  }
  /// The share of live_route.csv's length that `navigator match` of `nmea` also drives.
  double routeShareOfMatch(const std::string& nmea) {
    EXPECT_EQ(runCommand(nav_ + " match --map " + map_ + " --gps " + nmea + " --route-out " +
                         dir_.file("match_route.csv"))
                  .exit_code,
              0);
    const std::string pairs =
        dir_.write("match_pairs.csv", routeAsPairs(dir_.file("match_route.csv")));
    const JsonResult e = runJson(nav_ + " eval --json --map " + map_ + " --route " +
                                 dir_.file("live_route.csv") + " --gt-route " + pairs);
    return numberAt(e.json, "/route_accuracy");
  }
  /// `log` replayed by gpsfake on loopback at `port` and read by `live --gpsd --map` (it retries
  /// until gpsfake's gpsd listens) into track.csv and live_route.csv.
  CommandResult liveThroughGpsfake(const std::string& log, const std::string& port) {
    return runCommand("(gpsfake -1 -q -t -W 2 -P " + port + " -c 0.002 " + log + " > " +
                      dir_.file("gpsfake.log") + " 2>&1 & " + nav_ + " live --gpsd 127.0.0.1:" +
                      port + " --gpsd-wait-s 3 --map " + map_ + " --out " + dir_.file("track.csv") +
                      " --route-out " + dir_.file("live_route.csv") + "; s=$?; wait; exit $s)");
  }
  TempDir dir_;
  std::string nav_ = navigator();
  std::string map_;
};

TEST_F(Live,
       GivenGpsfakeReplayingTheKubickaDriveWhenLiveReadsGpsdThenEveryFixIsARowAndTheRouteIsMatchs) {
  // GIVEN the real drive's NMEA behind 600 epochs without a fix (the receiver acquiring, while
  // live connects), replayed by gpsfake on loopback
  const std::string log = dir_.write("replay.nmea", epochsWithoutAFix() + readFile(kNmea));
  const std::string port = std::to_string(29000 + ::getpid() % 900);
  // WHEN live reads gpsd (it retries until gpsfake's gpsd listens)
  const CommandResult r = liveThroughGpsfake(log, port);
  // gpsfake's gpsd ends with the file: live connects again for --gpsd-wait-s, then gives up
  // with exit 1 (a supervisor can tell), every row and the route kept
  ASSERT_EQ(r.exit_code, 1) << r.output << readFile(dir_.file("gpsfake.log"));
  EXPECT_NE(r.output.find("the GPS source is gone"), std::string::npos) << r.output;
  // THEN one TRACK row per fix, flushed as it came, and a latency figure
  EXPECT_EQ(lineCount(dir_.file("track.csv")), 1501u) << r.output;
  EXPECT_NE(r.output.find("GPS fixes: 1500"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("latency from the GPS read to the row's flush: median"),
            std::string::npos);
  // AND the route shares >= 99 % of its length with `navigator match` on the same NMEA file
  EXPECT_GE(routeShareOfMatch(kNmea), 0.99);
}

/// The NMEA of `text` with every RMC's and VTG's speed and course 0.00, as gpsbabel writes
/// NMEA from a GPX that has no speeds (the usual way to replay a GPX through gpsfake).
std::string zeroSpeedAndCourse(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.size() < 7 || line[0] != '$') continue;
    std::vector<std::string> f;
    std::stringstream cells(line.substr(1, line.find('*') - 1));
    for (std::string c; std::getline(cells, c, ',');) f.push_back(c);
    const std::string type = f[0].substr(2);
    if (type == "RMC" && f.size() > 8) f[7] = f[8] = "0.00";
    if (type == "VTG" && f.size() > 7) f[1] = f[5] = f[7] = "0.00";
    std::string body;
    for (std::size_t i = 0; i < f.size(); ++i) body += (i ? "," : "") + f[i];
    out += sentence(body);
  }
  return out;
}

TEST_F(Live, GivenGpsfakeReplayingNmeaWithZeroSpeedsWhenLiveReadsGpsdThenTheCarStillMoves) {
  // GIVEN the real drive's NMEA with 0.00 knots and 0.00 deg in every RMC and VTG while its
  // fixes move at up to 30 m/s, behind 600 epochs without a fix, replayed by gpsfake
  const std::string log =
      dir_.write("zero.nmea", epochsWithoutAFix() + zeroSpeedAndCourse(readFile(kNmea)));
  const std::string port = std::to_string(29900 + ::getpid() % 90);
  // WHEN live reads gpsd with the map
  const CommandResult r = liveThroughGpsfake(log, port);
  // gpsfake's gpsd ends with the file: live connects again for --gpsd-wait-s, then gives up
  // with exit 1 (a supervisor can tell), every row and the route kept
  ASSERT_EQ(r.exit_code, 1) << r.output << readFile(dir_.file("gpsfake.log"));
  EXPECT_NE(r.output.find("the GPS source is gone"), std::string::npos) << r.output;
  // THEN the zeros are refused (counted, reported), the fixes' motion moves the car, the
  // matcher runs at nearly every fix and the route is `match`'s (before: 0 epochs, 0 points)
  EXPECT_NE(r.output.find("speeds and"), std::string::npos) << r.output;
  const double epochs = test::capturedNumber(r.output, "map: ([0-9]+) matcher epochs");
  EXPECT_GE(epochs, 1400.0) << r.output;
  EXPECT_GE(routeShareOfMatch(kNmea), 0.98);
}

TEST_F(Live, GivenNmeaOnStandardInputWhenLiveRunsThenOneRowPerEpochAndNmeaOutReadsBack) {
  const CommandResult r =
      runCommand("(" + nav_ + " live --nmea - --map " + map_ + " --out " + dir_.file("t.csv") +
                 " --nmea-out " + dir_.file("out.nmea") + " < " + kNmea + ")");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(lineCount(dir_.file("t.csv")), 1501u);
  // The estimate as NMEA: RMC + GGA per row, dated, read back by navigator's own reader
  const CommandResult back = runCommand(nav_ + " inspect " + dir_.file("out.nmea"));
  ASSERT_EQ(back.exit_code, 0) << back.output;
  EXPECT_NE(back.output.find("fixes: 1500 "), std::string::npos) << back.output;
  EXPECT_NE(back.output.find("2000-01-01T00:00:01Z"), std::string::npos) << back.output;
}

TEST_F(Live, GivenAStreamThatStaysOpenWhenSigintComesThenExit0AndEveryRowIsKept) {
  const std::string fifo = dir_.file("gps.fifo");
  ASSERT_EQ(runCommand("mkfifo " + fifo).exit_code, 0);
  // The writer keeps the FIFO open 20 s after the drive; SIGINT comes after 2 s.
  const CommandResult r = runCommand(
      "((cat " + kNmea + "; sleep 20) > " + fifo + " 2>/dev/null & " + nav_ + " live --nmea " +
      fifo + " --out " + dir_.file("t.csv") + " & pid=$!; sleep 2; kill -INT $pid; wait $pid)");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("ended by a signal"), std::string::npos) << r.output;
  EXPECT_EQ(lineCount(dir_.file("t.csv")), 1501u);
}

TEST_F(Live, GivenTheRav4SensorsAsAStreamWhenLiveRunsThenItsTrackIsRunsTrack) {
  const std::string drive = dataPath("rav4_i280.csv");
  ASSERT_EQ(runCommand(nav_ + " run --causal --drive " + drive + " --declination-deg 12.81 --out " +
                       dir_.file("run.csv"))
                .exit_code,
            0);
  const CommandResult r =
      runCommand("(" + nav_ + " live --sensors - --declination-deg 12.81 --out " +
                 dir_.file("live.csv") + " < " + drive + ")");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(lineCount(dir_.file("live.csv")), 6257u);
  EXPECT_EQ(readFile(dir_.file("live.csv")), readFile(dir_.file("run.csv")));
}

TEST_F(Live, GivenNoGpsdListeningWhenLiveStartsThenExit2NamesTheAddress) {
  const CommandResult r =
      runCommand(nav_ + " live --gpsd 127.0.0.1:1 --gpsd-wait-s 0 --out " + dir_.file("t.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("127.0.0.1:1"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace nav::test
