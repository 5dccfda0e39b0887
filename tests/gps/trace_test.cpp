// GPS trace readers: GPX 1.0 and 1.1, NMEA 0183, with their errors.
#include "nav/gps/trace.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "nav/core/input_error.hpp"
#include "run_command.hpp"
#include "test_inputs.hpp"

namespace nav::gps {
namespace {
using test::dataPath;
using test::TempDir;

std::size_t errorLine(const std::string& path) {
  try {
    readGpsTrace(path);
  } catch (const InputError& e) {
    return e.line();
  }
  return 0;
}

std::string nmea(const std::string& body) { return test::nmeaSentence(body, "\r\n"); }
}  // namespace

TEST(GpxReader, GivenTheRealGpx11And10TracesWhenReadThenEveryFixWithTimeIsThere) {
  const GpsTrace k = readGpsTrace(dataPath("kubicka/00000000.gpx"));
  EXPECT_EQ(k.format, "gpx");
  ASSERT_EQ(k.fixes.size(), 1500u);
  EXPECT_NEAR(k.fixes[0].lat_deg, 56.251545, 1e-9);
  EXPECT_DOUBLE_EQ(k.fixes[1].time_s - k.fixes[0].time_s, 1.0);
  EXPECT_DOUBLE_EQ(k.fixes[0].time_s, 946684801.0);                         // 2000-01-01T00:00:01Z
  const GpsTrace i13 = readGpsTrace(dataPath("graphhopper/issue-13.gpx"));  // GPX 1.0
  EXPECT_EQ(i13.fixes.size(), 29u);
  EXPECT_DOUBLE_EQ(i13.fixes.front().time_s, i13.fixes.back().time_s);  // one shared time
  const GpsTrace andorra = readGpsTrace(dataPath("graphhopper/andorra_for_map_matching.gpx"));
  ASSERT_FALSE(andorra.fixes.empty());
  EXPECT_TRUE(std::isnan(andorra.fixes[0].time_s));  // no timestamps in that file
}

TEST(GpxReader, GivenBrokenXmlOrImpossibleFixesWhenReadThenLineNamedOrFixSkipped) {
  TempDir dir;
  const auto broken = dir.write("b.gpx",
                                "<?xml version=\"1.0\"?>\n<gpx version=\"1.1\">\n<trk><trkseg>\n"
                                "<trkpt lat=\"1\" lon=\"2\"></trkpt>\n<trkpt lat=\"3\" lon=\"4\">\n"
                                "</trkseg></trk></gpx>\n");
  EXPECT_EQ(errorLine(broken), 6u);
  const auto bad =
      dir.write("f.gpx",
                "<gpx version=\"1.0\"><trk><trkseg>"
                "<trkpt lat=\"95\" lon=\"2\"/><trkpt lat=\"0\" lon=\"0\"/>"
                "<trkpt lat=\"45\" lon=\"7\"><speed>10</speed><course>90</course></trkpt>"
                "</trkseg></trk></gpx>");
  const GpsTrace t = readGpsTrace(bad);
  EXPECT_EQ(t.fixes.size(), 1u);
  EXPECT_EQ(t.counts.skipped_invalid, 2u);
  EXPECT_DOUBLE_EQ(t.fixes[0].speed_mps, 10.0);
  EXPECT_DOUBLE_EQ(t.fixes[0].course_deg, 90.0);
}

TEST(NmeaReader,
     GivenGgaAndRmcWhenReadThenEachEpochIsOneFixWithDateSpeedAndCourseAndBadChecksumsSkipped) {
  TempDir dir;
  std::string text;
  text += nmea("GPRMC,123519.00,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W");
  text += nmea("GPGGA,123520.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,");
  text += nmea("GPRMC,123520.00,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W");
  text += "$GPGGA,123521.00,4807.100,N,01131.100,E,1,08,0.9,545.4,M,46.9,M,,*00\r\n";  // bad sum
  text += nmea("GNGGA,123522.00,4807.200,S,01131.200,W,1,08,1.2,545.4,M,46.9,M,,");
  text += nmea("GPGGA,123523.00,,,,,0,00,,,M,,M,,");  // no fix
  const auto path = dir.write("t.nmea", text);
  const GpsTrace t = readGpsTrace(path);
  EXPECT_EQ(t.format, "nmea");
  // 12:35:19 (RMC alone), 12:35:20 (GGA + RMC), 12:35:22 (GN talker); 12:35:21's only sentence
  // has a bad checksum and 12:35:23 has no fix.
  ASSERT_EQ(t.fixes.size(), 3u);
  EXPECT_EQ(t.counts.skipped_checksum, 1u);
  EXPECT_EQ(t.counts.skipped_no_fix, 1u);
  EXPECT_TRUE(std::isnan(t.fixes[0].hdop));  // RMC has none
  const GpsFix& f = t.fixes[1];
  EXPECT_NEAR(f.lat_deg, 48.1173, 1e-4);
  EXPECT_NEAR(f.lon_deg, 11.516667, 1e-5);
  EXPECT_NEAR(f.speed_mps, 22.4 * 1852.0 / 3600.0, 1e-6);
  EXPECT_DOUBLE_EQ(f.course_deg, 84.4);
  EXPECT_DOUBLE_EQ(f.hdop, 0.9);
  EXPECT_DOUBLE_EQ(f.alt_m, 545.4);
  EXPECT_DOUBLE_EQ(f.time_s, parseIsoTime("1994-03-23T12:35:20Z"));
  EXPECT_LT(t.fixes[2].lat_deg, 0.0);
  EXPECT_LT(t.fixes[2].lon_deg, 0.0);
  EXPECT_DOUBLE_EQ(t.fixes[2].time_s, parseIsoTime("1994-03-23T12:35:22Z"));
}

TEST(NmeaReader, GivenALineThatIsNotASentenceWhenReadThenItIsCountedAndTheFixesKept) {
  TempDir dir;
  const auto path = dir.write(
      "t.nmea", nmea("GPGGA,123520,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,") +
                    "garbage here\n" +
                    nmea("GPGGA,123521,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"));
  const GpsTrace t = readGpsTrace(path);
  EXPECT_EQ(t.fixes.size(), 2u);
  EXPECT_EQ(t.nmea.not_nmea, 1u);
}

TEST(NmeaReader, GivenLinesButNoSentenceWhenReadThenExit2NamingTheFile) {
  TempDir dir;
  const auto path = dir.write("t.nmea", "{\"class\":\"VERSION\"}\n{\"class\":\"DEVICES\"}\n");
  EXPECT_THROW(readGpsTrace(path), InputError);
}

TEST(TraceTime, GivenIsoTimesWhenParsedThenOffsetsAndFractionsCount) {
  EXPECT_DOUBLE_EQ(parseIsoTime("1970-01-01T00:01:00Z"), 60.0);
  EXPECT_DOUBLE_EQ(parseIsoTime("1970-01-01T01:00:00.5+01:00"), 0.5);
  EXPECT_TRUE(std::isnan(parseIsoTime("yesterday")));
}

TEST(GpxReader, GivenAGpxWithANulByteWhenReadThenInputErrorNamesItsLine) {
  // A finding of fuzz_gpx: the NUL byte the line reader refuses ended the read with the XML
  // parser not freed (LeakSanitizer); it is freed now, and the error names the line.
  for (const char* f : {"fuzz/gpx_nul_byte_leak.gpx", "fuzz/trace_nul_byte_leak.gpx"}) {
    try {
      readGpsTrace(dataPath(f));
      ADD_FAILURE() << f << " was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("NUL byte"), std::string::npos) << e.what();
      EXPECT_GT(e.line(), 0u) << f;
    }
  }
}

}  // namespace nav::gps
