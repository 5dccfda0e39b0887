// Hardening, second round (issue 28): live and batch lose no data, one absurd number does not
// blind the filter, hostile streams and files do not hang a command. Hangs are tested under
// `timeout`: a hang is the failure (exit 124).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "run_command.hpp"
#include "test_inputs.hpp"

namespace nav::test {
namespace {

class Hardening2 : public ::testing::Test {
 protected:
  void SetUp() override {
    map_ = dir_.file("m.gpkg");
    sample_ = dir_.file("sample.csv");
    ASSERT_TRUE(monacoMapAndSample(map_, sample_));
  }
  /// `sample_` with `edit` applied to each data row (cells split at commas; the header and
  /// comments pass unchanged), written to `name`.
  std::string editedSample(const std::string& name,
                           const std::function<void(std::vector<std::string>&)>& edit) {
    std::istringstream in(readFile(sample_));
    std::ostringstream out;
    std::string line;
    bool header = true;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#' || header) {
        if (!line.empty() && line[0] != '#') header = false;
        out << line << '\n';
        continue;
      }
      std::vector<std::string> cells;
      std::stringstream ss(line);
      std::string c;
      while (std::getline(ss, c, ',')) cells.push_back(c);
      if (line.back() == ',') cells.emplace_back();
      edit(cells);
      for (std::size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << cells[i];
      out << '\n';
    }
    return dir_.write(name, out.str());
  }
  JsonResult runSample(const std::string& drive, const std::string& extra = "") {
    return runJson(navigator() + " run --quiet --json --drive " + drive + " --out " +
                   dir_.file("t.csv") + extra);
  }
  TempDir dir_;
  std::string map_, sample_;
};

/// The start of a gpsd stand-in in Python: listening on the port of argv[1]; t0 the drive's start.
constexpr const char* kGpsdStandIn = R"PY(import datetime, json, socket, sys, time
s = socket.socket()
s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
s.bind(("127.0.0.1", int(sys.argv[1])))
s.listen(1)
t0 = datetime.datetime(2024, 5, 18, 8, 58, tzinfo=datetime.timezone.utc)
)PY";

// Sample columns: 0 time, 1 yaw, 2 mag_x, 3 mag_y, 4 speed, 5 odo, 6 lat, 7 lon, 8 hdop, ...
constexpr int kTime = 0, kYaw = 1, kLat = 6, kHdop = 8;

TEST_F(Hardening2, GivenLiveWhenAnOutputIsAnInputThenExit2AndTheInputIsUntouched) {
  const std::string before = readFile(sample_);
  ASSERT_EQ(runCommand("ln -s " + map_ + " " + dir_.file("link.gpkg")).exit_code, 0);
  const std::string map_bytes = readFile(map_);
  for (const std::string& args : {" --sensors " + sample_ + " --out " + sample_,
                                  " --sensors " + sample_ + " --map " + map_ + " --out " + map_,
                                  " --sensors " + sample_ + " --map " + map_ +
                                      " --out /dev/null --route-out " + dir_.file("link.gpkg")}) {
    const CommandResult r = runCommand(navigator() + " live --quiet" + args);
    EXPECT_EQ(r.exit_code, 2) << args << r.output;
    EXPECT_NE(r.output.find("is the same file as"), std::string::npos) << r.output;
  }
  EXPECT_EQ(readFile(sample_), before);
  EXPECT_EQ(readFile(map_), map_bytes);
}

TEST_F(Hardening2, GivenADriveWithoutAPositionWhenRunWithAStateThenTheCalibrationIsSaved) {
  // GIVEN the sample with its GPS cells emptied (gyro, compass and odometer only)
  const std::string drive = editedSample("no_gps.csv", [](std::vector<std::string>& c) {
    for (std::size_t k = kLat; k <= 10 && k < c.size(); ++k) c[k].clear();
  });
  const std::string state = dir_.file("car.state");
  // WHEN run saves its state
  const JsonResult r = runSample(drive, " --state " + state);
  // THEN it succeeds, and the state has the calibration and no position
  EXPECT_EQ(r.exit_code, 0) << r.errors;
  const std::string text = readFile(state);
  EXPECT_NE(text.find("gyro_bias_dps"), std::string::npos) << text;
  EXPECT_EQ(text.find("lat_deg"), std::string::npos) << text;
}

TEST_F(Hardening2, GivenAStatePathThatIsNotAStateFileWhenRunThenTheFileIsKept) {
  const std::string state = dir_.write("notes.txt", "my notes, not a state\n");
  const JsonResult r = runSample(sample_, " --state " + state);
  EXPECT_EQ(r.exit_code, 0) << r.errors;
  EXPECT_NE(r.errors.find("the file is kept"), std::string::npos) << r.errors;
  EXPECT_EQ(readFile(state), "my notes, not a state\n");
}

TEST_F(Hardening2, GivenOneFixWithAnAbsurdHdopWhenRunThenItAloneIsRefused) {
  // GIVEN the sample, and the same with one fix's HDOP 1e200 (it squares to infinity)
  bool done = false;
  const std::string drive = editedSample("absurd.csv", [&](std::vector<std::string>& c) {
    if (!done && std::atof(c[kTime].c_str()) > 300.0 && !c[kLat].empty()) {
      c[kHdop] = "1e200";
      done = true;
    }
  });
  const JsonResult clean = runSample(sample_);
  const JsonResult bad = runSample(drive);
  ASSERT_EQ(clean.exit_code, 0);
  ASSERT_EQ(bad.exit_code, 0) << bad.errors;
  // THEN one fix fewer is used, the filter never restarts, the track is as good
  EXPECT_EQ(numberAt(bad.json, "/filter/recoveries"), 0.0);
  EXPECT_GE(numberAt(bad.json, "/gps/fused"), numberAt(clean.json, "/gps/fused") - 2.0);
  EXPECT_LT(numberAt(bad.json, "/truth/position_error_m/rms"),
            numberAt(clean.json, "/truth/position_error_m/rms") * 1.05);
}

TEST_F(Hardening2, GivenAGyroGapWithTheClockJumpingWhenRunThenItIsATimeJumpAndTheHeadingHolds) {
  // GIVEN the sample with the gyro missing 100-102 s and the clock 1e6 s on from 101 s
  const std::string drive = editedSample("jump.csv", [](std::vector<std::string>& c) {
    const double t = std::atof(c[kTime].c_str());
    if (t >= 100.0 && t < 102.0) c[kYaw].clear();
    if (t >= 101.0) {
      char buf[32];
      std::snprintf(buf, sizeof(buf), "%.1f", t + 1e6);
      c[kTime] = buf;
    }
  });
  const JsonResult clean = runSample(sample_);
  const JsonResult jump = runSample(drive);
  ASSERT_EQ(jump.exit_code, 0) << jump.errors;
  // THEN it counts a time jump and the heading stays near the clean run's (before: 91 deg RMS)
  EXPECT_GE(numberAt(jump.json, "/samples/time_jumps"), 1.0);
  const double clean_rms = numberAt(clean.json, "/truth/heading_error_deg/rms");
  const double jump_rms = numberAt(jump.json, "/truth/heading_error_deg/rms");
  std::printf("heading RMS clean %.2f deg, clock jump in a gyro gap %.2f deg\n", clean_rms,
              jump_rms);
  EXPECT_LT(jump_rms, clean_rms + 1.0);
}

TEST_F(Hardening2, GivenDevZeroWhenInspectedThenExit2AtOnce) {
  const CommandResult r = runCommand("timeout 20 " + navigator() + " inspect /dev/zero");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("NUL byte"), std::string::npos) << r.output;
}

TEST_F(Hardening2, GivenAFifoAFolderOrALinkLoopAsTheMapWhenRunThenExit2SayingWhat) {
  ASSERT_EQ(runCommand("mkfifo " + dir_.file("fifo.gpkg") + " && mkdir " + dir_.file("dir.gpkg") +
                       " && ln -s loop.gpkg " + dir_.file("loop.gpkg"))
                .exit_code,
            0);
  const std::pair<const char*, const char*> cases[] = {{"fifo.gpkg", "not a regular file"},
                                                       {"dir.gpkg", "is a folder"},
                                                       {"loop.gpkg", "symbolic links"}};
  for (const auto& [name, says] : cases) {
    const CommandResult r =
        runCommand("timeout 20 " + navigator() + " run --quiet --drive " + sample_ + " --map " +
                   dir_.file(name) + " --out " + dir_.file("t.csv"));
    EXPECT_EQ(r.exit_code, 2) << name << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << name << r.output;
  }
}

TEST_F(Hardening2, GivenAMapWhoseRtreeIsAnEndlessViewOrEmptyWhenReadByAreaThenExit2SayingSo) {
  // GIVEN two copies of the map: the R-tree replaced by a view over an endless recursive query,
  // and the R-tree emptied
  const std::string hostile = dir_.file("hostile.gpkg"), empty = dir_.file("empty.gpkg");
  const CommandResult made = runCommand(
      "cp " + map_ + " " + hostile + " && cp " + map_ + " " + empty +
      " && python3 -c \"import sqlite3, sys\n"
      "h = sqlite3.connect(sys.argv[1])\n"
      "h.executescript('DROP TABLE rtree_roads_geom; CREATE VIEW rtree_roads_geom AS WITH "
      "RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM c) SELECT x AS id, 0.0 AS minx, "
      "1e9 AS maxx, 0.0 AS miny, 1e9 AS maxy FROM c;')\n"
      "h.commit()\n"
      "e = sqlite3.connect(sys.argv[2])\n"
      "e.executescript('DELETE FROM rtree_roads_geom;')\n"
      "e.commit()\" " +
      hostile + " " + empty);
  ASSERT_EQ(made.exit_code, 0) << made.output;
  // WHEN run reads the drive's area through it
  for (const auto& [map, says] : {std::pair<std::string, const char*>{hostile, "not an R-tree"},
                                  {empty, "holds 0 entries"}}) {
    const CommandResult r =
        runCommand("timeout 60 " + navigator() + " run --quiet --drive " + sample_ + " --map " +
                   map + " --map-load area --out " + dir_.file("t.csv"));
    // THEN it says what is wrong with the map, at once
    EXPECT_EQ(r.exit_code, 2) << map << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << r.output;
  }
}

TEST_F(Hardening2, GivenAMapWithAGeneratedColumnWhenReadThenExit2BeforeItsExpressionRuns) {
  // GIVEN the map with a generated column added to its roads (one that makes a 1 GB blob)
  const std::string hostile = dir_.file("generated.gpkg");
  const CommandResult made = runCommand(
      "cp " + map_ + " " + hostile +
      " && python3 -c \"import sqlite3, sys\n"
      "h = sqlite3.connect(sys.argv[1])\n"
      "h.execute('ALTER TABLE roads ADD COLUMN big BLOB GENERATED ALWAYS AS (zeroblob(1000000000)) "
      "VIRTUAL')\n"
      "h.commit()\" " +
      hostile);
  ASSERT_EQ(made.exit_code, 0) << made.output;
  // WHEN run reads it, under a 600 MB memory limit
  const CommandResult r =
      runCommand("(ulimit -v 600000; timeout 60 " + navigator() + " run --quiet --drive " +
                 sample_ + " --map " + hostile + " --out " + dir_.file("t.csv") + ")");
  // THEN it refuses the map, naming the table
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("generated column"), std::string::npos) << r.output;
}

TEST_F(Hardening2, GivenLiveOnStandardInputWhenItEndsThenTheNextReaderReadsAsBefore) {
  // GIVEN a pipe that live reads first and python after it
  const CommandResult r =
      runCommand("printf 'not nmea\\n' | sh -c '" + navigator() +
                 " live --quiet --nmea - --out /dev/null; python3 -c \"import fcntl, os; "
                 "print(\\\"nonblocking\\\" if fcntl.fcntl(0, fcntl.F_GETFL) & os.O_NONBLOCK else "
                 "\\\"blocking\\\")\"'");
  // THEN standard input is blocking again
  EXPECT_NE(r.output.find("blocking"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("nonblocking"), std::string::npos) << r.output;
}

TEST_F(Hardening2, GivenANewlineFloodAndAnEndlessLineWhenLiveReadsThemThenMemoryStaysBounded) {
  // GIVEN 300 MB of empty lines, then 50 MB without a newline, through standard input, with
  // the process's memory limited to 600 MB
  const CommandResult r = runCommand(
      "(ulimit -v 600000; { head -c 300000000 /dev/zero | tr '\\0' '\\n'; head -c 50000000 "
      "/dev/zero | tr '\\0' x; } | timeout 120 " +
      navigator() + " live --nmea - --out /dev/null)");
  // THEN live reads it to its end (a flood held whole, or the endless line, would not fit)
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("lines skipped"), std::string::npos) << r.output;
}

TEST_F(Hardening2, GivenYesThroughStandardInputWhenRunIsInterruptedThenItStopsAtOnce) {
  // GIVEN an endless stream as the drive; WHEN SIGINT comes after a second
  const CommandResult r =
      runCommand("yes | timeout --preserve-status -s INT 1 " + navigator() +
                 " run --quiet --drive - --out " + dir_.file("t.csv") + "; echo status $?");
  // THEN it stops with 130 (before: it copied until the disk was full, ignoring the signal)
  EXPECT_NE(r.output.find("status 130"), std::string::npos) << r.output;
  EXPECT_NE(runCommand("test -e " + dir_.file("t.csv")).exit_code, 0) << "no track written";
}

TEST_F(Hardening2,
       GivenAGpsdThatRestartsAndSendsHostileReportsWhenLiveReadsItThenItReconnectsAndSkipsThem) {
  // GIVEN a gpsd stand-in: a first connection with an HDOP of -1, a TPV off the globe and one
  // stamped 9999-12-31 among 20 good fixes, then it closes (a restart); a second connection
  // with 20 more fixes; then it is gone
  const std::string server = dir_.write("gpsd.py", std::string(kGpsdStandIn) + R"PY(
def tpv(i, lat=48.0, when=None):
    when = when or (t0 + datetime.timedelta(seconds=i)).strftime("%Y-%m-%dT%H:%M:%S.000Z")
    return json.dumps({"class": "TPV", "mode": 3, "time": when, "lat": lat + i * 1e-4,
                       "lon": 11.0, "speed": 11.1, "track": 0.0})
for session in range(2):
    c, _ = s.accept()
    lines = ['{"class":"VERSION","release":"3.22","proto_major":3,"proto_minor":14}']
    if session == 0:
        lines.append('{"class":"SKY","hdop":-1}')
    for i in range(20):
        lines.append(tpv(session * 20 + i))
        if session == 0 and i == 10:
            lines.append(tpv(0, lat=95.0))
            lines.append(tpv(11, when="9999-12-31T23:59:59.000Z"))
    c.sendall(("\n".join(lines) + "\n").encode())
    time.sleep(0.5)
    c.close()
s.close()
)PY");
  const std::string port = std::to_string(30000 + ::getpid() % 900);
  // WHEN live reads it
  const CommandResult r =
      runCommand("(python3 " + server + " " + port + " & sleep 0.5; " + navigator() +
                 " live --gpsd 127.0.0.1:" + port + " --gpsd-wait-s 2 --out " +
                 dir_.file("track.csv") + "; s=$?; wait; exit $s)");
  // THEN it connected again after the restart, skipped the hostile reports, and when gpsd was
  // gone for good it ended with exit 1, every row kept
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("connecting again"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("after 2100"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the GPS source is gone"), std::string::npos) << r.output;
  const std::string track = readFile(dir_.file("track.csv"));
  EXPECT_EQ(std::count(track.begin(), track.end(), '\n'), 41) << r.output;  // header + 40 fixes
  EXPECT_EQ(track.find("9999"), std::string::npos);
}

TEST_F(Hardening2,
       GivenAGpsdClockThatJumpsBackAnHourWhenLiveReadsItThenStaleFixesAreSkippedUntilItStays) {
  // GIVEN a gpsd stand-in: 20 fixes, 5 stamped an hour earlier, 10 more in order, then 12 an
  // hour and a bit earlier, one after the other (the receiver's clock was set back and stays)
  const std::string server = dir_.write("gpsd_back.py", std::string(kGpsdStandIn) + R"PY(
def tpv(sec, k):
    when = (t0 + datetime.timedelta(seconds=sec)).strftime("%Y-%m-%dT%H:%M:%S.000Z")
    return json.dumps({"class": "TPV", "mode": 3, "time": when, "lat": 48.0 + k * 1e-4,
                       "lon": 11.0, "speed": 11.1, "track": 0.0})
secs = list(range(20)) + [i - 3600 for i in range(5)] + [20 + i for i in range(10)] + \
       [100 - 3600 + i for i in range(12)]
c, _ = s.accept()
lines = ['{"class":"VERSION","release":"3.22","proto_major":3,"proto_minor":14}']
lines += [tpv(sec, k) for k, sec in enumerate(secs)]
c.sendall(("\n".join(lines) + "\n").encode())
time.sleep(0.5)
c.close()
s.close()
)PY");
  const std::string port = std::to_string(31000 + ::getpid() % 900);
  // WHEN live reads it
  const CommandResult r =
      runCommand("(python3 " + server + " " + port + " & sleep 0.5; " + navigator() +
                 " live --gpsd 127.0.0.1:" + port + " --gpsd-wait-s 2 --out " +
                 dir_.file("track.csv") + "; s=$?; wait; exit $s)");
  // THEN the five stale fixes and the first nine of the new clock are skipped (warned once,
  // counted), the tenth starts the new clock: 20 + 10 + 3 rows, none out of order but that one
  EXPECT_NE(r.output.find("is before the last row's"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("taken as a new clock"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("fixes skipped for their time (before the last row's, or after "
                          "2100): 14"),
            std::string::npos)
      << r.output;
  const std::string track = readFile(dir_.file("track.csv"));
  EXPECT_EQ(std::count(track.begin(), track.end(), '\n'), 34) << r.output;  // header + 33
}

}  // namespace
}  // namespace nav::test
