// The C ABI (navigator/navigator.h): the C replay program and the Python binding give the track
// `navigator run` gives; errors come back as statuses and text, never as exceptions.
#include "navigator/navigator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "run_command.hpp"
#include "test_inputs.hpp"
#include "track_compare.hpp"

namespace nav::test {
namespace {

class CApi : public ::testing::Test {
 protected:
  TempDir dir_;
};

TEST_F(CApi, GivenTheRav4LogWhenReplayedByTheCProgramThenItsTrackIsNavigatorRunsTrack) {
  // GIVEN the track of `navigator run` and the C program's on the real RAV4 log, with one
  // config file for both (the declination: `run` reads ahead to the first fix, the C ABI
  // cannot; the log's compass speaks before its first fix)
  const std::string drive = dataPath("rav4_i280.csv");
  const std::string cfg = dir_.write("rav4.conf", "declination_deg = 12.81\n");
  ASSERT_EQ(runCommand(navigator() + " run --causal --drive " + drive + " --config " + cfg +
                       " --out " + dir_.file("run.csv"))
                .exit_code,
            0);
  const CommandResult c = runCommand(std::string(NAV_CAPI_REPLAY_EXE) + " " + drive + " " +
                                     dir_.file("c.csv") + " - " + cfg);
  ASSERT_EQ(c.exit_code, 0) << c.output;
  // THEN row for row, every value of the C ABI is the run's (TRACK.csv rounds them)
  const Rows run = csvRows(dir_.file("run.csv")), capi = csvRows(dir_.file("c.csv"));
  ASSERT_EQ(run.size(), 6256u);
  ASSERT_EQ(capi.size(), run.size());
  // TRACK columns: time 0, lat 1, lon 2, heading 3, heading_sd 4, pos_sd 5, speed 6, way_id 14
  const int track_col[] = {0, 1, 2, 3, 4, 5, 6};
  const char* names[] = {"time", "lat", "lon", "heading", "heading_sd", "pos_sd", "speed"};
  std::size_t positioned = 0;
  for (std::size_t i = 0; i < run.size(); ++i) {
    for (int k = 0; k < 7; ++k) expectSameAsTrack(capi[i][k], run[i][track_col[k]], names[k], i);
    if (!run[i][1].empty()) ++positioned;
    if (HasFailure()) break;
  }
  EXPECT_GT(positioned, 6000u);  // the comparison covers positions, not only NaNs
}

TEST_F(CApi, GivenThePythonExampleWhenItReplaysTheRav4LogThenItIsBitIdenticalToTheCProgram) {
  const std::string drive = dataPath("rav4_i280.csv");
  const std::string cfg = dir_.write("rav4.conf", "declination_deg = 12.81\n");
  ASSERT_EQ(runCommand(std::string(NAV_CAPI_REPLAY_EXE) + " " + drive + " " + dir_.file("c.csv") +
                       " - " + cfg)
                .exit_code,
            0);
  const CommandResult py = runCommand(
      "(" NAV_PYTHON_ENV "NAVIGATOR_LIBRARY=" + std::string(NAV_LIBNAVIGATOR) +
      " PYTHONPATH=" NAV_PYTHON_DIR " python3 " NAV_PYTHON_DIR "/examples/replay_drive.py " +
      drive + " " + dir_.file("py.csv") + " --config " + cfg + ")");
  ASSERT_EQ(py.exit_code, 0) << py.output;
  // %.17g both sides: equal text is equal bits (and the C track is the run's, test above)
  const std::string c_text = readFile(dir_.file("c.csv"));
  EXPECT_GT(c_text.size(), 500000u);
  EXPECT_EQ(readFile(dir_.file("py.csv")), c_text);
}

TEST_F(CApi, GivenTheMonacoSampleAndMapWhenReplayedByTheCProgramThenTrackAndMatchedWaysAreRuns) {
  const std::string map = dir_.file("monaco.gpkg"), drive = dir_.file("monaco.csv");
  ASSERT_TRUE(monacoMapAndSample(map, drive));
  const std::string cfg = dir_.write("m.conf", "declination_deg = 1.5\n");
  ASSERT_EQ(runCommand(navigator() + " run --causal --drive " + drive + " --map " + map +
                       " --config " + cfg + " --out " + dir_.file("run.csv"))
                .exit_code,
            0);
  ASSERT_EQ(runCommand(std::string(NAV_CAPI_REPLAY_EXE) + " " + drive + " " + dir_.file("c.csv") +
                       " " + map + " " + cfg)
                .exit_code,
            0);
  const Rows run = csvRows(dir_.file("run.csv")), capi = csvRows(dir_.file("c.csv"));
  ASSERT_EQ(run.size(), 18000u);
  ASSERT_EQ(capi.size(), run.size());
  std::size_t matched = 0;
  for (std::size_t i = 0; i < run.size(); ++i) {
    for (int k = 0; k < 7; ++k) expectSameAsTrack(capi[i][k], run[i][k], "column", i);
    const std::string way = capi[i][7] == "0" ? "" : capi[i][7];
    EXPECT_EQ(way, run[i][14]) << "way_id row " << i;
    if (!way.empty()) ++matched;
    if (HasFailure()) break;
  }
  EXPECT_GT(matched, 17000u);
}

TEST_F(CApi, GivenAMissingMapWhenCreatedThenNullAndTheErrorNamesTheFile) {
  nav_engine* h = nav_engine_create("/nonexistent/map.gpkg", nullptr);
  EXPECT_EQ(h, nullptr);
  EXPECT_NE(std::string(nav_last_error(nullptr)).find("/nonexistent/map.gpkg"), std::string::npos)
      << nav_last_error(nullptr);
}

TEST_F(CApi, GivenABadConfigWhenCreatedThenNullAndTheErrorNamesTheLine) {
  const std::string cfg = dir_.write("bad.conf", "gyro.noise_dps = 0.1\nno.such_key = 1\n");
  EXPECT_EQ(nav_engine_create(nullptr, cfg.c_str()), nullptr);
  EXPECT_NE(std::string(nav_last_error(nullptr)).find(cfg + ":2:"), std::string::npos)
      << nav_last_error(nullptr);
}

TEST_F(CApi, GivenNullArgumentsWhenCalledThenEinvalAndNothingCrashes) {
  EXPECT_EQ(nav_push_gyro(nullptr, 0.0, 0.0), NAV_EINVAL);
  EXPECT_EQ(nav_push_gps(nullptr, nullptr), NAV_EINVAL);
  nav_engine* h = nav_engine_create(nullptr, nullptr);
  ASSERT_NE(h, nullptr) << nav_last_error(nullptr);
  EXPECT_EQ(nav_push_gps(h, nullptr), NAV_EINVAL);
  EXPECT_EQ(nav_get_estimate(h, nullptr), NAV_EINVAL);
  EXPECT_EQ(nav_set_start(h, 91.0, 0.0, NAN), NAV_EINVAL);
  // An impossible sample is counted and skipped by the engine, not an error of the API.
  EXPECT_EQ(nav_push_gyro(h, NAN, 1.0), NAV_OK);
  nav_engine_destroy(h);
  nav_engine_destroy(nullptr);
  EXPECT_EQ(nav_abi_version(), NAV_ABI_VERSION);
}

TEST_F(CApi, GivenAStartedEngineWhenItsStateIsSavedAndRestoredThenTheNewEngineStartsThere) {
  nav_engine* a = nav_engine_create(nullptr, nullptr);
  ASSERT_NE(a, nullptr);
  ASSERT_EQ(nav_set_declination(a, 2.0), NAV_OK);
  ASSERT_EQ(nav_set_start(a, 43.7384, 7.4246, 90.0), NAV_OK);
  for (int i = 1; i <= 50; ++i) {
    ASSERT_EQ(nav_push_gyro(a, 0.1 * i, 0.0), NAV_OK);
    ASSERT_EQ(nav_push_speed(a, 0.1 * i, 10.0, 0), NAV_OK);
  }
  nav_estimate ea;
  ASSERT_EQ(nav_get_estimate(a, &ea), NAV_OK);
  const std::string state = dir_.file("car.state");
  ASSERT_EQ(nav_save_state(a, state.c_str()), NAV_OK) << nav_last_error(a);
  EXPECT_EQ(nav_save_state(a, "/nonexistent/dir/car.state"), NAV_EIO);
  EXPECT_NE(std::string(nav_last_error(a)).find("/nonexistent/dir/car.state"), std::string::npos);
  nav_engine_destroy(a);

  nav_engine* b = nav_engine_create(nullptr, nullptr);
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(nav_restore_state(b, dir_.file("missing.state").c_str()), NAV_EIO);
  ASSERT_EQ(nav_restore_state(b, state.c_str()), NAV_OK) << nav_last_error(b);
  nav_estimate eb;
  ASSERT_EQ(nav_get_estimate(b, &eb), NAV_OK);
  EXPECT_NEAR(eb.lat_deg, ea.lat_deg, 1e-7);
  EXPECT_NEAR(eb.lon_deg, ea.lon_deg, 1e-7);
  EXPECT_NEAR(eb.heading_deg, 90.0, 1.0);
  EXPECT_GT(ea.lon_deg, 7.4246 + 0.0005);  // it drove ~50 m east (0.0006 deg)
  EXPECT_EQ(eb.way_id, 0);
  nav_engine_destroy(b);
}

/// A car driving north at 15 m/s from 43.7 N, 7.42 E: the fix at second `i`.
nav_gps_fix northFix(int i, bool zero_initialised) {
  nav_gps_fix f;
  if (zero_initialised) {
    f = nav_gps_fix{};  // as C programmers write `nav_gps_fix f = {0};`
  } else {
    nav_gps_fix_init(&f);
  }
  f.time_s = 1000.0 + i;
  f.lat_deg = 43.7 + 15.0 * i / 111132.0;
  f.lon_deg = 7.42;
  f.acc_m = 3.0;
  return f;
}

TEST_F(CApi, GivenAGpsOnlyClientWhenItPushesFixesAloneThenTheEstimateFollowsTheCar) {
  for (const bool zero : {false, true}) {
    // GIVEN an engine fed nothing but 121 fixes of a car driving north at 15 m/s (a phone, a
    // gpsd-only head unit), once with fixes made by nav_gps_fix_init and once by `= {0}`
    nav_engine* h = nav_engine_create(nullptr, nullptr);
    ASSERT_NE(h, nullptr) << nav_last_error(nullptr);
    ASSERT_EQ(nav_set_declination(h, 0.0), NAV_OK);
    for (int i = 0; i <= 120; ++i) {
      const nav_gps_fix f = northFix(i, zero);
      ASSERT_EQ(nav_push_gps(h, &f), NAV_OK) << nav_last_error(h);
      if (i < 10) continue;
      // THEN from 10 s on it follows the car: within 10 m, heading within 5 deg, at speed
      nav_estimate e;
      ASSERT_EQ(nav_get_estimate(h, &e), NAV_OK);
      EXPECT_NEAR(e.time_s, f.time_s, 1e-9) << "zero " << zero;
      const double north_m = (e.lat_deg - f.lat_deg) * 111132.0;
      const double east_m = (e.lon_deg - f.lon_deg) * 111320.0 * std::cos(43.7 * M_PI / 180.0);
      EXPECT_LT(std::hypot(north_m, east_m), 10.0) << "zero " << zero << " t " << i;
      EXPECT_LT(std::abs(std::remainder(e.heading_deg, 360.0)), 5.0)
          << "zero " << zero << " t " << i;
      EXPECT_NEAR(e.speed_mps, 15.0, 2.0) << "zero " << zero << " t " << i;
      if (HasFailure()) break;
    }
    nav_engine_destroy(h);
  }
}

TEST_F(CApi, GivenAFixItCannotUseWhenPushedThenEinvalNamesTheFieldAndASuccessClearsIt) {
  nav_engine* h = nav_engine_create(nullptr, nullptr);
  ASSERT_NE(h, nullptr);
  nav_gps_fix f = northFix(0, false);
  f.acc_m = 1e200;  // squares to infinity
  EXPECT_EQ(nav_push_gps(h, &f), NAV_EINVAL);
  EXPECT_NE(std::string(nav_last_error(h)).find("acc_m"), std::string::npos) << nav_last_error(h);
  f = northFix(0, false);
  f.hdop = 1e200;
  EXPECT_EQ(nav_push_gps(h, &f), NAV_EINVAL);
  EXPECT_NE(std::string(nav_last_error(h)).find("hdop"), std::string::npos) << nav_last_error(h);
  f = northFix(0, false);
  f.lat_deg = f.lon_deg = 0.0;
  EXPECT_EQ(nav_push_gps(h, &f), NAV_EINVAL);
  f = northFix(0, false);
  EXPECT_EQ(nav_push_gps(h, &f), NAV_OK);
  EXPECT_STREQ(nav_last_error(h), "") << "a call that succeeds clears the error";
  nav_engine_destroy(h);
}

TEST_F(CApi, GivenAnEngineWithoutAPositionWhenItsStateIsSavedThenItIsAValidState) {
  nav_engine* h = nav_engine_create(nullptr, nullptr);
  ASSERT_NE(h, nullptr);
  for (int i = 1; i <= 50; ++i) ASSERT_EQ(nav_push_gyro(h, 0.1 * i, 0.5), NAV_OK);
  const std::string state = dir_.file("no_position.state");
  ASSERT_EQ(nav_save_state(h, state.c_str()), NAV_OK) << nav_last_error(h);
  EXPECT_EQ(readFile(state).find("lat_deg"), std::string::npos);
  nav_engine* b = nav_engine_create(nullptr, nullptr);
  EXPECT_EQ(nav_restore_state(b, state.c_str()), NAV_OK) << nav_last_error(b);
  nav_engine_destroy(b);
  nav_engine_destroy(h);
}

TEST_F(CApi, GivenDevZeroOrAFifoAsAStateWhenRestoredThenNavEioAtOnce) {
  ASSERT_EQ(runCommand("mkfifo " + dir_.file("fifo")).exit_code, 0);
  nav_engine* h = nav_engine_create(nullptr, nullptr);
  ASSERT_NE(h, nullptr);
  for (const std::string& path : {std::string("/dev/zero"), dir_.file("fifo"), dir_.path()}) {
    EXPECT_EQ(nav_restore_state(h, path.c_str()), NAV_EIO) << path;
    EXPECT_NE(std::string(nav_last_error(h)).find(path), std::string::npos) << nav_last_error(h);
  }
  nav_engine_destroy(h);
}

}  // namespace
}  // namespace nav::test
