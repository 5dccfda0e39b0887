// Issue 25: errors that point at the real mistake, and scores that never call nothing
// perfect. Each case as a new user meets it, through the command line.
#include <gtest/gtest.h>

#include <string>

#include "run_command.hpp"
#include "test_inputs.hpp"

namespace nav::test {
namespace {

bool says(const CommandResult& r, const std::string& text) {
  return r.output.find(text) != std::string::npos;
}

TEST(Mistakes, GivenAGpxOrNmeaTraceWhenRunAsADriveLogThenTheErrorSaysWhatItIsAndWhatReadsIt) {
  TempDir dir;
  const auto gpx = runCommand(navigator() + " run --drive " + dataPath("kubicka/00000000.gpx") +
                              " --out " + dir.file("t.csv"));
  EXPECT_EQ(gpx.exit_code, 2);
  EXPECT_TRUE(says(gpx, "00000000.gpx:1: this is a GPX (XML) trace, not a drive log"))
      << gpx.output;
  EXPECT_TRUE(says(gpx, "navigator match --gps")) << gpx.output;
  EXPECT_FALSE(says(gpx, "quot")) << gpx.output;  // no talk of CSV quoting
  const auto nmea = runCommand(navigator() + " run --drive " + dataPath("kubicka/00000000.nmea") +
                               " --out " + dir.file("t.csv"));
  EXPECT_EQ(nmea.exit_code, 2);
  EXPECT_TRUE(says(nmea, "this is an NMEA log, not a drive log")) << nmea.output;
}

TEST(Mistakes, GivenASemicolonSeparatedLogWhenRunThenTheErrorNamesTheSeparator) {
  TempDir dir;
  const std::string log = dir.write("semi.csv", "time_s;yaw_rate_dps;speed_mps\n0,0;1,5;10\n");
  const auto r = runCommand(navigator() + " run --drive " + log + " --out " + dir.file("t.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(says(r,
                   "semi.csv:1: the header has no time_s column: its cells are separated by "
                   "';', a drive log's by ','"))
      << r.output;
}

TEST(Mistakes, GivenAStrayArgumentOrAValueToASwitchWhenRunThenExit2NamingIt) {
  TempDir dir;
  const std::string base =
      navigator() + " run --drive " + dataPath("rav4_i280.csv") + " --out " + dir.file("t.csv");
  const auto stray = runCommand(base + " banana");
  EXPECT_EQ(stray.exit_code, 2);
  EXPECT_TRUE(says(stray, "navigator run: unexpected argument 'banana'")) << stray.output;
  const auto robust = runCommand(base + " --smooth robust");
  EXPECT_EQ(robust.exit_code, 2);
  EXPECT_TRUE(says(robust, "unexpected argument 'robust' (--smooth takes no value)"))
      << robust.output;
  // one prefix, not "navigator: navigator run:"
  const auto missing = runCommand(navigator() + " run --out " + dir.file("t.csv"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_TRUE(says(missing, "navigator run: --drive is required")) << missing.output;
  EXPECT_FALSE(says(missing, "navigator: navigator")) << missing.output;
  // a command that takes one file still refuses a second
  const auto two = runCommand(navigator() + " inspect " + dataPath("rav4_i280.csv") + " extra");
  EXPECT_EQ(two.exit_code, 2);
  EXPECT_TRUE(says(two, "unexpected argument 'extra'")) << two.output;
}

TEST(Mistakes, GivenATraceTheMapDoesNotCoverWhenMatchedThenExit2AsRunSays) {
  TempDir dir;
  const std::string map = dir.file("m.gpkg"), sample = dir.file("s.csv");
  ASSERT_TRUE(monacoMapAndSample(map, sample));
  const auto r = runCommand(navigator() + " match --map " + map + " --gps " +
                            dataPath("kubicka/00000000.gpx") + " --route-out " + dir.file("r.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(says(r, "this map does not cover the trace")) << r.output;
  EXPECT_FALSE(says(r, "nothing matched")) << r.output;
}

TEST(Mistakes, GivenOneMatchedPieceWhenSummarisedThenOnePieceNotOnePieces) {
  TempDir dir;
  const std::string map = dir.file("k.gpkg");
  ASSERT_TRUE(kubickaMap(map));
  const auto r = runCommand(navigator() + " match --quiet --map " + map + " --gps " +
                            dataPath("kubicka/00000000.gpx") + " --route-out " + dir.file("r.csv"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(says(r, "in 1 piece (0 breaks")) << r.output;
}

TEST(Mistakes, GivenTheUsageLinesWhenPrintedThenTheyListEveryOptionAndScenario) {
  EXPECT_TRUE(
      says(runCommand(navigator() + " inspect --help"), "inspect FILE [--gap-s S] [--json]"));
  const auto sim = runCommand(navigator() + " simulate --help");
  EXPECT_TRUE(says(sim, "ramps")) << sim.output;
  EXPECT_TRUE(says(sim, "gyro-only")) << sim.output;
}

/// The RAV4 drive (60 s, truth columns) run to a track in `dir`.
std::string rav4Track(const TempDir& dir) {
  const std::string track = dir.file("rav4_track.csv");
  const auto r = runCommand(navigator() + " run --quiet --date 2018-08-02 --drive " +
                            dataPath("rav4_i280.csv") + " --out " + track);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return track;
}

TEST(NotScored, GivenADriveShorterThanScoreAfterWhenScoredThenNotScoredWithTheReasonNotAZero) {
  TempDir dir;
  const std::string track = rav4Track(dir);
  const std::string base =
      navigator() + " eval --track " + track + " --drive " + dataPath("rav4_i280.csv");
  const auto text = runCommand(base);
  EXPECT_EQ(text.exit_code, 0) << text.output;
  EXPECT_TRUE(says(text,
                   "heading error: not scored (the drive's truth lasts 59.9 s, shorter "
                   "than --score-after 120 s)"))
      << text.output;
  EXPECT_FALSE(says(text, "RMS 0.000")) << text.output;
  const auto j = runJson(base + " --json");
  ASSERT_EQ(j.exit_code, 0) << j.errors;
  EXPECT_TRUE(j.json["heading_error_deg"].is_null());
  EXPECT_NE(j.json["not_scored"]["heading_error_deg"].get<std::string>().find("--score-after"),
            std::string::npos);
  EXPECT_GT(j.json["position_error_m"]["count"].get<int>(), 1000);  // the position is scored
  // run says the same where it used to leave the heading out
  const auto run = runCommand(navigator() + " run --quiet --date 2018-08-02 --drive " +
                              dataPath("rav4_i280.csv") + " --out " + dir.file("t2.csv"));
  EXPECT_TRUE(says(run, "heading error: not scored (the drive's truth lasts")) << run.output;
}

TEST(NotScored, GivenTheWrongDriveForATrackWhenScoredThenExit2NamingWhatDoesNotMatch) {
  TempDir dir;
  const std::string track = rav4Track(dir);
  // another drive's truth, 9,000 km away
  const auto far = runCommand(navigator() + " eval --track " + track + " --drive " +
                              dataPath("berlin/berlin_potsdamer_platz.csv"));
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_TRUE(says(far, "km apart (median): is this the drive the track was made from?"))
      << far.output;
  // a truth at times the track does not cover
  const std::string later =
      dir.write("later.csv",
                "time_s,true_lat_deg,true_lon_deg,true_heading_deg\n1000,37.7,-122.4,10\n"
                "1001,37.7,-122.4,10\n");
  const auto apart = runCommand(navigator() + " eval --track " + track + " --drive " + later);
  EXPECT_EQ(apart.exit_code, 2);
  EXPECT_TRUE(says(apart, "does not overlap the track")) << apart.output;
}

TEST(NotScored, GivenAGroundTruthRouteOfAnotherMapWhenScoredThenExit2NotAPerfectZero) {
  TempDir dir;
  const std::string map = dir.file("m.gpkg"), sample = dir.file("s.csv");
  ASSERT_TRUE(monacoMapAndSample(map, sample));
  const std::string route = dir.write("route.csv", "osm_node_id,piece\n1,0\n2,0\n");
  const auto r = runCommand(navigator() + " eval --route " + route + " --gt-route " +
                            dataPath("kubicka/gt_route_nodes.csv") + " --map " + map);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(says(r, "is it a route of another map?")) << r.output;
  EXPECT_FALSE(says(r, "route mismatch: 0.0000")) << r.output;
}

TEST(TrackSource, GivenAGpsOutageWithoutAMapWhenReplayedThenItsRowsSayDeadReckoning) {
  // GIVEN the RAV4 drive with GPS withheld from 20 s to 50 s
  TempDir dir;
  const std::string track = dir.file("t.csv");
  ASSERT_EQ(runCommand(navigator() + " run --quiet --date 2018-08-02 --gps-outage 20:50 --drive " +
                       dataPath("rav4_i280.csv") + " --out " + track)
                .exit_code,
            0);
  // THEN the rows from 2.5 s into the outage to its end say dr, those after the fixes return gps
  const auto in_outage = runCommand("awk -F, 'NR > 1 && $1 >= 22.6 && $1 < 50 { print $14 }' " +
                                    track + " | sort | uniq -c");
  EXPECT_TRUE(says(in_outage, " dr\n")) << in_outage.output;
  EXPECT_FALSE(says(in_outage, "gps")) << in_outage.output;
  const auto after =
      runCommand("awk -F, 'NR > 1 && $1 >= 51 { print $14 }' " + track + " | sort | uniq -c");
  EXPECT_TRUE(says(after, " gps\n")) << after.output;
  EXPECT_FALSE(says(after, " dr\n")) << after.output;
}

TEST(OneDefault, GivenNoDateWhenADriveWithRelativeTimesIsExportedThenItsDayIsTodayAsTheModels) {
  // The magnetic model's default is today; the exports' times used 1970-01-01.
  TempDir dir;
  const std::string gpx = dir.file("t.gpx");
  ASSERT_EQ(runCommand(navigator() + " run --quiet --drive " + dataPath("rav4_i280.csv") +
                       " --out " + dir.file("t.csv") + " --gpx " + gpx)
                .exit_code,
            0);
  std::string today = runCommand("date -u +%Y-%m-%d").output;
  today.resize(10);
  const std::string text = readFile(gpx);
  EXPECT_NE(text.find("<time>" + today + "T"), std::string::npos) << today;
  EXPECT_EQ(text.find("1970-01-01"), std::string::npos);
  EXPECT_TRUE(says(runCommand(navigator() + " run --help"), "GPX/GeoJSON times"));
}

}  // namespace
}  // namespace nav::test
