// navigator perturb: named faults applied to a drive log, reproducibly from a seed, the truth
// left as it was; bad specs refused with exit 2.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "run_command.hpp"

namespace nav {
namespace {
using test::dataPath;
using test::navigator;
using test::readFile;
using test::runCommand;
using test::TempDir;

/// The data rows of a drive log as cells (comments and the header left out).
std::vector<std::vector<std::string>> cellsOf(const std::string& text, std::string& header) {
  std::istringstream in(text);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  header.clear();
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header.empty()) {
      header = line;
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

int column(const std::string& header, const std::string& name) {
  std::stringstream ss(header);
  int i = 0;
  for (std::string c; std::getline(ss, c, ','); ++i) {
    if (c == name) return i;
  }
  return -1;
}

}  // namespace

TEST(Perturb, GivenAJumpAndASeedWhenPerturbedTwiceThenTheSameBytesAndOnlyTheWindowMoved) {
  TempDir dir;
  const std::string in = dataPath("rav4_i280.csv"), a = dir.file("a.csv"), b = dir.file("b.csv");
  // GIVEN the RAV4 log WHEN a 75-m jump from 20 s for 20 s is applied twice with seed 3
  for (const std::string& out : {a, b}) {
    const auto r = runCommand(navigator() + " perturb --quiet --drive " + in + " --out " + out +
                              " --fault jump:20,20,75 --seed 3");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("jump:20,20,75: 194 rows changed"), std::string::npos) << r.output;
  }
  // THEN the outputs are the same bytes
  EXPECT_EQ(readFile(a), readFile(b));
  // AND the fixes inside the window moved 75 m, those outside and every truth cell did not
  std::string h_in, h_out;
  const auto before = cellsOf(readFile(in), h_in), after = cellsOf(readFile(a), h_out);
  ASSERT_EQ(before.size(), after.size());
  const int lat_in = column(h_in, "gps_lat_deg"), lat_out = column(h_out, "gps_lat_deg");
  const int tlat_in = column(h_in, "true_lat_deg"), tlat_out = column(h_out, "true_lat_deg");
  ASSERT_GE(lat_out, 0);
  ASSERT_GE(tlat_out, 0);
  int moved = 0, kept = 0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    const double t = std::stod(before[i][0]);
    const std::string& la = before[i][static_cast<std::size_t>(lat_in)];
    if (!before[i][static_cast<std::size_t>(tlat_in)].empty()) {
      EXPECT_DOUBLE_EQ(std::stod(after[i][static_cast<std::size_t>(tlat_out)]),
                       std::stod(before[i][static_cast<std::size_t>(tlat_in)]));
    }
    if (la.empty()) continue;
    const double shift_m =
        std::abs(std::stod(after[i][static_cast<std::size_t>(lat_out)]) - std::stod(la)) * 111320.0;
    if (t >= 20.0 && t < 40.0) {
      EXPECT_LE(shift_m, 75.01) << t;
      moved += shift_m > 0.0;
    } else {
      EXPECT_EQ(shift_m, 0.0) << t;
      ++kept;
    }
  }
  EXPECT_EQ(moved, 194);  // the log's fixes with 20 <= t < 40
  EXPECT_GT(kept, 300);
  // AND another seed draws another bearing
  ASSERT_EQ(runCommand(navigator() + " perturb --quiet --drive " + in + " --out " +
                       dir.file("c.csv") + " --fault jump:20,20,75 --seed 4")
                .exit_code,
            0);
  EXPECT_NE(readFile(a), readFile(dir.file("c.csv")));
}

TEST(Perturb, GivenBadFaultSpecsWhenPerturbedThenExit2NamingTheFaultAndWhatItTakes) {
  TempDir dir;
  const std::string base =
      navigator() + " perturb --drive " + dataPath("rav4_i280.csv") + " --out " + dir.file("o");
  for (const auto& [spec, says] : std::vector<std::pair<std::string, std::string>>{
           {"jump:1", "jump takes START_S,DURATION_S,OFFSET_M"},
           {"outage:50:20", "A must be before B"},
           {"gyro-scale:2", "within -0.5..0.5"},
           {"warp:3", "unknown fault 'warp'"},
           {"first-fix:x,3", "'x' is not a number"}}) {
    const auto r = runCommand(base + " --fault " + spec);
    EXPECT_EQ(r.exit_code, 2) << spec;
    EXPECT_NE(r.output.find(says), std::string::npos) << spec << ": " << r.output;
  }
  const auto none = runCommand(base);
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.output.find("at least one --fault"), std::string::npos) << none.output;
  // Nothing was written by any of them.
  EXPECT_NE(runCommand("test -e " + dir.file("o")).exit_code, 0);
}

TEST(Perturb, GivenSpeedZeroInGpsWhenRunThenTheContradictedSpeedsAreCountedAndTheTrackHolds) {
  TempDir dir;
  const std::string drive = dir.file("zero.csv");
  ASSERT_EQ(runCommand(navigator() + " perturb --quiet --drive " + dataPath("rav4_i280.csv") +
                       " --out " + drive + " --fault speed-zero-in-gps")
                .exit_code,
            0);
  const auto r = test::runJson(navigator() + " run --quiet --json --date 2018-08-02 --drive " +
                               drive + " --out " + dir.file("t.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.errors;
  // Every fix's 0.00 speed and course contradicted by its motion (all but the first ones, before
  // a baseline of 2 s), none fused as a course
  EXPECT_GE(test::numberAt(r.json, "/gps/speed_contradicted"), 550.0);
  EXPECT_GE(test::numberAt(r.json, "/gps/course_contradicted"), 550.0);
  EXPECT_EQ(test::numberAt(r.json, "/gps/course_fused"), 0.0);
  // and the position holds from the motion of the fixes and the car's own sensors
  EXPECT_LE(test::numberAt(r.json, "/truth/position_error_m/median"), 2.5);
}

}  // namespace nav
