// The README's figures from real data, measured again (issue 25: a stale figure fails): each
// row here runs the command the figure came from, formats its figures as the README does and
// finds them in that row. Rows measured by benchmarks (timings) say where and when instead.
#include <gtest/gtest.h>

#include <cstdio>
#include <regex>
#include <string>

#include "run_command.hpp"
#include "test_inputs.hpp"

namespace nav::test {
namespace {

/// The README's line that starts with `row` (a table row's first cell), or "".
std::string readmeRow(const std::string& row) {
  const std::string readme = readFile(NAV_SOURCE_DIR "/README.md");
  const std::size_t at = readme.find("| " + row);
  if (at == std::string::npos) return {};
  return readme.substr(at, readme.find('\n', at) - at);
}

/// The first capture of `pattern` in `text`, or "".
std::string captured(const std::string& text, const std::string& pattern) {
  std::smatch m;
  return std::regex_search(text, m, std::regex(pattern)) ? m[1].str() : std::string();
}

std::string fixed(double v, int decimals) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

TEST(ReadmeFigures, GivenTheRealBerlinDriveWhenRunForwardThenTheReadmeRowHasItsFigures) {
  const std::string row = readmeRow("**real** Berlin Potsdamer Platz (283 s");
  ASSERT_FALSE(row.empty());
  TempDir dir;
  const auto r = runCommand(navigator() + " run --quiet --drive " +
                            dataPath("berlin/berlin_potsdamer_platz.csv") + " --out " +
                            dir.file("t.csv") + " --min-speed-mps 2 --score-after 60");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double started = std::stod(captured(r.output, "started at ([0-9.]+) s"));
  const double heading = std::stod(captured(r.output, "heading error: RMS ([0-9.]+)"));
  const double position = std::stod(captured(r.output, "position error: RMS ([0-9.]+)"));
  const std::string h3 =
      captured(r.output, "heading error within 1/2/3 sd: [0-9.]+ / [0-9.]+ / ([0-9.]+)");
  EXPECT_NE(row.find("GPS motion at " + fixed(started, 1) + " s"), std::string::npos) << row;
  EXPECT_NE(row.find("heading RMS " + fixed(heading, 2) + " deg"), std::string::npos) << row;
  EXPECT_NE(row.find("RMS " + fixed(position, 1) + " m"), std::string::npos) << row;
  EXPECT_NE(row.find("heading " + h3 + " %"), std::string::npos) << row;
}

TEST(ReadmeFigures, GivenTheRealRav4LogWithGpsWithheldWhenRunThenTheReadmeRowHasItsDrift) {
  const std::string row = readmeRow("**real** RAV4 log, GPS withheld 20-50 s");
  ASSERT_FALSE(row.empty());
  TempDir dir;
  const auto r = runCommand(navigator() + " run --quiet --date 2018-08-02 --gps-outage 20:50 " +
                            "--score-after 2 --drive " + dataPath("rav4_i280.csv") + " --out " +
                            dir.file("t.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double driven = std::stod(captured(r.output, "gps outage [0-9.-]+ s: ([0-9.]+) m driven"));
  const double end = std::stod(captured(r.output, "end error ([0-9.]+) m"));
  const std::string pct = captured(r.output, "\\(([0-9.]+) % of distance\\)");
  EXPECT_NE(row.find(fixed(end, 1) + " m after " + fixed(driven, 0) + " m: " + pct + " %"),
            std::string::npos)
      << row;
}

TEST(ReadmeFigures, GivenTheRealKubickaTraceWhenEvaluatedEveryNthFixThenTheReadmeRowHasItsCells) {
  const std::string row = readmeRow("**real** Kubicka, `eval --every`");
  ASSERT_FALSE(row.empty());
  TempDir dir;
  const std::string map = dir.file("k.gpkg");
  ASSERT_TRUE(kubickaMap(map));
  const auto r =
      runCommand(navigator() + " eval --map " + map + " --gps " + dataPath("kubicka/00000000.gpx") +
                 " --gt-route " + dataPath("kubicka/gt_route_nodes.csv") + " --every 10,30,60,120");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::string cells;
  for (const char* every : {"10", "30", "60", "120"}) {
    const std::string mean =
        captured(r.output, std::string("\\n *") + every + " +[0-9]+ +([0-9.]+) +[0-9.]+");
    const std::string worst =
        captured(r.output, std::string("\\n *") + every + " +[0-9]+ +[0-9.]+ +([0-9.]+)");
    cells += (cells.empty() ? "" : "; ") + mean + " / " + worst;
  }
  EXPECT_NE(row.find(cells), std::string::npos) << cells << "\n" << row;
}

}  // namespace
}  // namespace nav::test
