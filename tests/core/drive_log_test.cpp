#include "nav/core/drive_log.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "nav/core/drive_log_samples.hpp"
#include "nav/core/input_error.hpp"
#include "run_command.hpp"

namespace nav {
namespace {

using test::TempDir;

// Reads every row of `text`; returns the InputError's line (0 if none was thrown).
std::size_t errorLine(const std::string& text, std::string* message = nullptr) {
  TempDir dir;
  const std::string path = dir.write("d.csv", text);
  try {
    DriveLogReader r(path);
    DriveLogRow row;
    while (r.next(row)) {
    }
  } catch (const InputError& e) {
    if (message) *message = e.what();
    EXPECT_EQ(e.file(), path);
    return e.line();
  }
  return 0;
}

}  // namespace

TEST(DriveLogRoundTrip, GivenCompactPrecisionWhenWrittenAndReadThenValuesKeepTheirStatedDigits) {
  TempDir dir;
  const std::string path = dir.file("compact.csv");
  DriveLogRow r;
  r.set(DriveColumn::kTime, 600.1000000000906);
  r.set(DriveColumn::kYawRate, 1.088337713394299);
  r.set(DriveColumn::kOdometer, 12345.678912345);
  r.set(DriveColumn::kGpsLat, 43.73018556426631);
  r.set(DriveColumn::kGpsLon, 7.412323866786222);
  {
    std::ofstream out(path);
    DriveLogWriter w(out,
                     {DriveColumn::kTime, DriveColumn::kYawRate, DriveColumn::kOdometer,
                      DriveColumn::kGpsLat, DriveColumn::kGpsLon},
                     DriveLogWriter::Precision::kCompact);
    w.write(r);
  }
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  std::getline(in, line);
  EXPECT_EQ(line, "600.1,1.088338,12345.67891,43.730185564,7.4123238668");
  DriveLogReader reader(path);
  DriveLogRow got;
  ASSERT_TRUE(reader.next(got));
  EXPECT_NEAR(got.value(DriveColumn::kGpsLat), 43.73018556426631, 1e-8);  // 1 mm
  EXPECT_NEAR(got.value(DriveColumn::kTime), 600.1, 1e-9);
}

TEST(DriveLogRoundTrip, GivenRowsWithGapsWhenWrittenAndReadThenEveryValueIsExact) {
  TempDir dir;
  const std::vector<DriveColumn> cols = {
      DriveColumn::kTime,  DriveColumn::kYawRate, DriveColumn::kMagX,   DriveColumn::kMagY,
      DriveColumn::kSpeed, DriveColumn::kGpsLat,  DriveColumn::kGpsLon, DriveColumn::kTrueHeading};
  std::vector<DriveLogRow> rows(200);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    DriveLogRow& r = rows[i];
    r.set(DriveColumn::kTime, 1000.0 + 0.1 * static_cast<double>(i));
    r.set(DriveColumn::kYawRate, std::sin(static_cast<double>(i)) * 17.123456789);
    if (i % 10 == 0) {
      r.set(DriveColumn::kMagX, 22.0 + 1e-9 * static_cast<double>(i));
      r.set(DriveColumn::kMagY, -3.25);
    }
    if (i % 3 == 0) r.set(DriveColumn::kSpeed, 13.0 / 3.0);
    if (i % 7 == 0) {
      r.set(DriveColumn::kGpsLat, 37.72100123456789);
      r.set(DriveColumn::kGpsLon, -122.4723);
    }
  }
  const std::string path = dir.file("round.csv");
  {
    std::ofstream out(path);
    DriveLogWriter w(out, cols);
    for (const auto& r : rows) w.write(r);
  }
  DriveLogReader reader(path);
  DriveLogRow got;
  std::size_t n = 0;
  while (reader.next(got)) {
    const DriveLogRow& want = rows[n];
    for (DriveColumn c : cols) {
      ASSERT_EQ(got.has(c), want.has(c)) << "row " << n << " column " << driveLogColumnName(c);
      if (want.has(c)) {
        EXPECT_EQ(got.value(c), want.value(c));
      }
    }
    EXPECT_EQ(got.line, n + 3);  // "# drive-log v1" and the header come first
    ++n;
  }
  EXPECT_EQ(n, rows.size());
  EXPECT_TRUE(reader.unknownColumns().empty());
}

TEST(DriveLogReader, GivenUnknownColumnsWhenReadThenIgnoredAndListedOnce) {
  TempDir dir;
  const auto path = dir.write("d.csv", "time_s,foo,yaw_rate_dps,bar\n0,x,1.5,\n0.1,y,2.5,z\n");
  DriveLogReader r(path);
  ASSERT_EQ(r.unknownColumns().size(), 2u);
  EXPECT_EQ(r.unknownColumns()[0], "foo");
  DriveLogRow row;
  ASSERT_TRUE(r.next(row));
  EXPECT_DOUBLE_EQ(gyroFromRow(row)->yaw_rate_dps, 1.5);
  ASSERT_TRUE(r.next(row));
  EXPECT_FALSE(r.next(row));
}

TEST(DriveLogReader, GivenCrlfBomAndCommentsWhenReadThenAccepted) {
  EXPECT_EQ(errorLine("\xEF\xBB\xBF# c\r\ntime_s,speed_mps\r\n# mid\r\n0,1\r\n1,2\r\n"), 0u);
}

struct BadCase {
  const char* name;
  const char* text;
  std::size_t line;
  const char* says;
};

class DriveLogBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(DriveLogBadInput, GivenABadFileWhenReadThenErrorNamesLineAndProblem) {
  const BadCase& c = GetParam();
  std::string msg;
  EXPECT_EQ(errorLine(c.text, &msg), c.line) << msg;
  EXPECT_NE(msg.find(c.says), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    AllCases, DriveLogBadInput,
    ::testing::Values(
        BadCase{"no_time", "# drive-log v1\nyaw_rate_dps,speed_mps\n1,2\n", 2, "no time_s"},
        BadCase{"not_number", "# drive-log v1\ntime_s,yaw_rate_dps\n0,1\n# c\n1,abc\n", 5,
                "not a finite number"},
        BadCase{"nan", "time_s,yaw_rate_dps\n0,1\n1,nan\n", 3, "not a finite number"},
        BadCase{"inf", "time_s,speed_mps\n0,inf\n", 2, "not a finite number"},
        BadCase{"backwards", "# a\n# b\ntime_s,speed_mps\n0,1\n2,1\n1,1\n", 6,
                "time goes backwards"},
        BadCase{"cells", "time_s,speed_mps\n0,1\n1,1,3\n", 3, "expected 2 cells"},
        BadCase{"quoting", "time_s,speed_mps\n0,\"1\n", 2, "broken quoting"},
        BadCase{"half_mag", "time_s,mag_x,mag_y\n0,1,2\n1,3,\n", 3, "mag_x without mag_y"},
        BadCase{"half_gps", "time_s,gps_lat_deg,gps_lon_deg\n0,,9\n", 2,
                "gps_lon_deg without gps_lat_deg"},
        BadCase{"half_header", "time_s,mag_x\n0,1\n", 1, "has mag_x but not mag_y"},
        BadCase{"empty_time", "time_s,speed_mps\n0,1\n,1\n", 3, "time_s is empty"},
        BadCase{"dup", "time_s,speed_mps,speed_mps\n", 1, "appears twice"}),
    [](const ::testing::TestParamInfo<BadCase>& i) { return std::string(i.param.name); });

TEST(DriveLogReader, GivenAMissingFileWhenOpenedThenErrorNamesTheFile) {
  try {
    DriveLogReader r("/nonexistent/drive.csv");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/drive.csv"), std::string::npos);
  }
}

}  // namespace nav
