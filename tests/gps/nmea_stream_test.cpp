// NMEA 0183 as real receivers write it: sentences grouped into one fix per epoch, whatever their
// order, dated from the nearest RMC, across midnight, without checksums, among gpsd JSON.
#include "nav/gps/nmea_stream.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "nav/gps/trace.hpp"
#include "test_inputs.hpp"

namespace nav::gps {
namespace {

constexpr double kKnot = 1852.0 / 3600.0;

std::string nmea(const std::string& body) { return test::nmeaSentence(body); }

/// Feeds the lines to a file-mode stream and returns every fix.
std::vector<GpsFix> readAll(const std::vector<std::string>& lines, NmeaCounts* counts = nullptr) {
  NmeaStream s(std::numeric_limits<std::size_t>::max());
  for (const auto& l : lines) s.push(l + "\r");
  s.finish();
  std::vector<GpsFix> out;
  GpsFix f;
  while (s.pop(f)) out.push_back(f);
  if (counts) *counts = s.counts();
  return out;
}

/// One u-blox epoch (GN talker): RMC, VTG, GGA, GSA, GSV, GLL, all at `hhmmss`.
std::vector<std::string> ubloxEpoch(const std::string& hhmmss, const std::string& lat,
                                    const std::string& knots, const std::string& course) {
  return {
      nmea("GNRMC," + hhmmss + ".00,A," + lat + ",N,01131.000,E," + knots + "," + course +
           ",180524,,,A"),
      nmea("GNVTG," + course + ",T,,M," + knots + ",N,99.9,K,A"),
      nmea("GNGGA," + hhmmss + ".00," + lat + ",N,01131.000,E,1,12,0.8,520.1,M,47.0,M,,"),
      nmea("GNGSA,A,3,01,02,03,04,05,,,,,,,,1.5,0.8,1.2"),
      nmea("GPGSV,3,1,11,01,45,123,40,02,30,050,38,03,10,300,25,04,60,200,44"),
      nmea("GNGLL," + lat + ",N,01131.000,E," + hhmmss + ".00,A,A"),
  };
}

}  // namespace

TEST(NmeaStream, GivenUbloxOrderWithRmcBeforeGgaWhenReadThenEveryFixHasSpeedCourseAndHdop) {
  // GIVEN three u-blox epochs (RMC first, GN talker, GSV under GP)
  std::vector<std::string> lines;
  for (int i = 0; i < 3; ++i) {
    const auto e =
        ubloxEpoch("08000" + std::to_string(i), "4807.0" + std::to_string(i) + "0", "10.0", "45.5");
    lines.insert(lines.end(), e.begin(), e.end());
  }
  // WHEN read
  NmeaCounts c;
  const auto fixes = readAll(lines, &c);
  // THEN one fix per epoch, with the speed and course of its RMC and the HDOP of its GGA
  ASSERT_EQ(fixes.size(), 3u);
  EXPECT_EQ(c.epochs, 3u);
  EXPECT_EQ(c.sentences, 18u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(fixes[i].speed_mps, 10.0 * kKnot, 1e-9);
    EXPECT_DOUBLE_EQ(fixes[i].course_deg, 45.5);
    EXPECT_DOUBLE_EQ(fixes[i].hdop, 0.8);
    EXPECT_DOUBLE_EQ(fixes[i].alt_m, 520.1);
    EXPECT_DOUBLE_EQ(fixes[i].time_s, parseIsoTime("2024-05-18T08:00:00Z") + i);
  }
  EXPECT_NEAR(fixes[2].lat_deg, 48.0 + 7.02 / 60.0, 1e-9);
}

TEST(NmeaStream, GivenRmcOnlyWhenReadThenEveryRmcIsAFixWithItsDateSpeedAndCourse) {
  const auto fixes = readAll({nmea("GPRMC,235959.00,A,4807.038,N,01131.000,E,5.0,270.0,311224,,,A"),
                              nmea("GPRMC,000000.00,A,4807.038,N,01131.010,E,5.0,270.0,010125,,,A"),
                              nmea("GPRMC,000001.00,V,,,,,,,010125,,,N")});
  ASSERT_EQ(fixes.size(), 2u);
  EXPECT_DOUBLE_EQ(fixes[0].time_s, parseIsoTime("2024-12-31T23:59:59Z"));
  EXPECT_DOUBLE_EQ(fixes[1].time_s, parseIsoTime("2025-01-01T00:00:00Z"));
  EXPECT_NEAR(fixes[1].speed_mps, 5.0 * kKnot, 1e-9);
  EXPECT_DOUBLE_EQ(fixes[1].course_deg, 270.0);
  EXPECT_TRUE(std::isnan(fixes[1].hdop));
}

TEST(NmeaStream, GivenRmcVtgAndGllWithoutGgaWhenReadThenPositionsComeFromRmcAndGll) {
  // GIVEN an epoch whose RMC says "no fix" but whose GLL has one, and VTG with the speed in km/h
  const auto fixes = readAll({nmea("GPGLL,4807.038,N,01131.000,E,101010.00,A,A"),
                              nmea("GPVTG,12.0,T,,M,,N,36.0,K,A"),
                              nmea("GPRMC,101011.00,A,4807.040,N,01131.000,E,1.0,13.0,020324,,,A"),
                              nmea("GPVTG,13.0,T,,M,1.0,N,1.852,K,A")});
  ASSERT_EQ(fixes.size(), 2u);
  EXPECT_NEAR(fixes[0].speed_mps, 10.0, 1e-9);  // VTG, km/h
  EXPECT_DOUBLE_EQ(fixes[0].course_deg, 12.0);
  // The GLL epoch before the first RMC takes that RMC's date.
  EXPECT_DOUBLE_EQ(fixes[0].time_s, parseIsoTime("2024-03-02T10:10:10Z"));
  EXPECT_NEAR(fixes[1].speed_mps, 1.0 * kKnot, 1e-9);  // RMC's speed wins over VTG's
}

TEST(NmeaStream, GivenGgaBeforeTheFirstRmcWhenReadThenItTakesThatRmcsDateWithoutAGap) {
  // GIVEN two GGA epochs before the first RMC, at 23:50 the day before its date
  const auto fixes =
      readAll({nmea("GPGGA,235000.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"),
               nmea("GPGGA,235001.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"),
               nmea("GPGGA,000002.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"),
               nmea("GPRMC,000002.00,A,4807.038,N,01131.000,E,0.0,,180524,,,A")});
  ASSERT_EQ(fixes.size(), 3u);
  // THEN the first two are on the 17th (the RMC's date less the midnight between), no 1.7e9-s gap
  EXPECT_DOUBLE_EQ(fixes[0].time_s, parseIsoTime("2024-05-17T23:50:00Z"));
  EXPECT_DOUBLE_EQ(fixes[1].time_s - fixes[0].time_s, 1.0);
  EXPECT_DOUBLE_EQ(fixes[2].time_s, parseIsoTime("2024-05-18T00:00:02Z"));
}

TEST(NmeaStream, GivenGgaOnlyAcrossMidnightWhenReadThenTimeRunsOnForwards) {
  NmeaCounts c;
  const auto fixes =
      readAll({nmea("GPGGA,235958.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"),
               nmea("GPGGA,235959.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"),
               nmea("GPGGA,000000.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"),
               nmea("GPGGA,000001.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,")},
              &c);
  ASSERT_EQ(fixes.size(), 4u);
  for (std::size_t i = 1; i < fixes.size(); ++i) {
    EXPECT_DOUBLE_EQ(fixes[i].time_s - fixes[i - 1].time_s, 1.0);
  }
  EXPECT_DOUBLE_EQ(fixes[0].time_s, 86398.0);  // seconds after the first midnight, no date
  EXPECT_EQ(c.undated, 4u);
}

TEST(NmeaStream, GivenSentencesWithoutChecksumsWhenReadThenTheyAreKeptAndCounted) {
  NmeaCounts c;
  const auto fixes =
      readAll({"$GPGGA,120000.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",
               "$GPRMC,120000.00,A,4807.038,N,01131.000,E,2.0,90.0,180524,,,A",
               "$GPGGA,120001.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*00"},
              &c);
  ASSERT_EQ(fixes.size(), 1u);
  EXPECT_EQ(c.no_checksum, 2u);
  EXPECT_EQ(c.bad_checksum, 1u);
  EXPECT_NEAR(fixes[0].speed_mps, 2.0 * kKnot, 1e-9);
}

TEST(NmeaStream, GivenAGpspipeRawCaptureWhenReadThenTheJsonLinesAreSkippedAndCounted) {
  NmeaCounts c;
  const auto fixes = readAll(
      {R"({"class":"VERSION","release":"3.22","rev":"3.22","proto_major":3,"proto_minor":14})",
       R"({"class":"DEVICES","devices":[{"class":"DEVICE","path":"/dev/ttyACM0"}]})",
       R"({"class":"WATCH","enable":true,"json":false,"nmea":true})",
       nmea("GPGGA,120000.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"),
       nmea("GPRMC,120000.00,A,4807.038,N,01131.000,E,2.0,90.0,180524,,,A")},
      &c);
  ASSERT_EQ(fixes.size(), 1u);
  EXPECT_EQ(c.not_nmea, 3u);
  EXPECT_DOUBLE_EQ(fixes[0].time_s, parseIsoTime("2024-05-18T12:00:00Z"));
}

TEST(NmeaStream, GivenALiveStreamWithoutDatesWhenMoreThanTheHeldEpochsArriveThenFixesFlowOut) {
  // GIVEN a live stream that holds 2 undated epochs
  NmeaStream s(2);
  GpsFix f;
  for (int i = 0; i < 4; ++i) {
    s.push(nmea("GPGGA,12000" + std::to_string(i) +
                ".00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"));
  }
  // WHEN the 4th epoch starts, 3 are closed, more than may wait: THEN the stream gives up
  // waiting for a date and the 3 go out timed by the time of day; the 4th is still open
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(s.pop(f));
    EXPECT_DOUBLE_EQ(f.time_s, 43200.0 + i);
  }
  EXPECT_FALSE(s.pop(f));
  s.finish();
  ASSERT_TRUE(s.pop(f));
  EXPECT_DOUBLE_EQ(f.time_s, 43203.0);
}

TEST(TraceSniff, GivenAGpspipeCaptureFileWhenReadAsATraceThenItIsNmea) {
  const std::string path = ::testing::TempDir() + "/gpspipe.nmea";
  std::FILE* out = std::fopen(path.c_str(), "w");
  ASSERT_NE(out, nullptr);
  std::fputs("{\"class\":\"VERSION\",\"release\":\"3.22\"}\n", out);
  std::fputs(
      (nmea("GPGGA,120000.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,") + "\n").c_str(),
      out);
  std::fclose(out);
  const GpsTrace t = readGpsTrace(path);
  EXPECT_EQ(t.format, "nmea");
  EXPECT_EQ(t.fixes.size(), 1u);
}

}  // namespace nav::gps
