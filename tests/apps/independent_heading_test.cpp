// The paper's own setting on drives nobody here tuned on: two 50-minute cold starts of compass
// and gyro only (no GPS) from a generator that shares no code with the project
// (tests/data/independent-heading/README.md), with the errors of Hoshino et al.: body
// magnetization unknown from t = 0 and stepping at 300 s, or the body effect rx 1.5, ry 0.5;
// disturbance bursts from t = 0; a drifting gyro bias. The truth columns are removed before the
// run and scored by `navigator eval` afterwards.
#include <gtest/gtest.h>

#include <string>

#include "run_command.hpp"

namespace nav {
namespace {
using test::dataPath;
using test::navigator;
using test::runCommand;
using test::runJson;
using test::TempDir;

struct HeadingScores {
  double rms_deg = 0.0, max_deg = 0.0, within_3sd = 0.0;
  double off_x = 0.0, off_y = 0.0, amp_x = 0.0, amp_y = 0.0;
};

/// Runs `drive` (gzip, truth in columns 6-8) without its truth, and scores the track against it.
HeadingScores runColdStart(const std::string& drive) {
  TempDir dir;
  const std::string in = dataPath("independent-heading/" + drive);
  const std::string stripped = dir.file("drive.csv"), track = dir.file("track.csv");
  EXPECT_EQ(runCommand("zcat '" + in + "' | cut -d, -f1-5 > '" + stripped + "'").exit_code, 0);
  const auto run = runJson(navigator() + " run --quiet --json --declination-deg -7.4 --drive " +
                           stripped + " --out " + track);
  EXPECT_EQ(run.exit_code, 0) << run.errors;
  const auto eval = runJson(navigator() + " eval --json --score-after 120 --consistency-after 30" +
                            " --track " + track + " --drive " + in);
  EXPECT_EQ(eval.exit_code, 0) << eval.errors;
  HeadingScores s;
  const auto& h = eval.json["heading_error_deg"];
  s.rms_deg = h["rms"].get<double>();
  s.max_deg = h["max"].get<double>();
  s.within_3sd = eval.json["heading_consistency"]["within_3sd"].get<double>();
  const auto& c = run.json["calibration"];
  s.off_x = c["compass_offset"][0].get<double>();
  s.off_y = c["compass_offset"][1].get<double>();
  s.amp_x = c["compass_semi_axes"][0].get<double>();
  s.amp_y = c["compass_semi_axes"][1].get<double>();
  std::printf(
      "[%s] heading after 120 s RMS %.2f max %.2f deg; within 3 sd from 30 s %.2f %%; "
      "offsets (%.3f, %.3f) semi-axes %.3f, %.3f\n",
      drive.c_str(), s.rms_deg, s.max_deg, 100.0 * s.within_3sd, s.off_x, s.off_y, s.amp_x,
      s.amp_y);
  return s;
}

}  // namespace

TEST(IndependentHeading, GivenAColdCompassWhoseMagnetizationStepsWhenRunWithoutGpsThenWithin5Deg) {
  // GIVEN the magnetization (4, -6) uT unknown from t = 0, (9, -2) uT from 300 s
  // WHEN run with compass and gyro alone
  const HeadingScores s = runColdStart("cold-start-magnet-step.csv.gz");
  // THEN the heading is within 5 deg after 120 s (RMS under 1 deg), its sd covers the error
  // 99 % of the time from 30 s, and the calibration ends within 1 uT and 2 % of the truth
  EXPECT_LE(s.max_deg, 5.0);
  EXPECT_LE(s.rms_deg, 1.0);
  EXPECT_GE(s.within_3sd, 0.99);
  EXPECT_NEAR(s.off_x, 9.0, 1.0);
  EXPECT_NEAR(s.off_y, -2.0, 1.0);
  EXPECT_NEAR(s.amp_x, 30.0, 0.02 * 30.0);
  EXPECT_NEAR(s.amp_y, 30.0, 0.02 * 30.0);
}

TEST(IndependentHeading, GivenAColdCompassWithTheBodyEffectWhenRunWithoutGpsThenWithin5Deg) {
  // GIVEN the body effect rx 1.5, ry 0.5 (semi-axes 45 and 15 uT) and the same magnetization
  // WHEN run with compass and gyro alone
  const HeadingScores s = runColdStart("cold-start-body-effect.csv.gz");
  // THEN as above
  EXPECT_LE(s.max_deg, 5.0);
  EXPECT_LE(s.rms_deg, 1.0);
  EXPECT_GE(s.within_3sd, 0.99);
  EXPECT_NEAR(s.off_x, 9.0, 1.0);
  EXPECT_NEAR(s.off_y, -2.0, 1.0);
  EXPECT_NEAR(s.amp_x, 45.0, 0.02 * 45.0);
  EXPECT_NEAR(s.amp_y, 15.0, 0.02 * 15.0);
}

}  // namespace nav
