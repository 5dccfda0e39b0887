// navigator report in a real browser: headless Chromium renders the page of the Monaco sample
// (with its map) and of the real RAV4 log (no map): nothing on the console, nothing fetched,
// the map, the two time plots and the compass plot drawn as SVG with their tracks, and a
// screenshot that is not blank.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "run_command.hpp"
#include "test_inputs.hpp"

namespace nav::test {
namespace {

inline std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

/// The data-count of the element of class `cls` (dots and roads are drawn as one path each).
int dataCount(const std::string& html, const std::string& cls) {
  const std::string key = "class=\"" + cls + "\" data-count=\"";
  const auto p = html.find(key);
  return p == std::string::npos ? 0 : std::stoi(html.substr(p + key.size()));
}

/// Distinct colours among the screenshot's pixels (PNG decoded with Python's zlib), or -1.
int distinctColours(const std::string& png) {
  const CommandResult r = runCommand(
      "python3 -c \"import struct,zlib,sys\n"
      "d=open('" +
      png +
      "','rb').read();p=8;idat=b'';w=h=0\n"
      "while p<len(d):\n"
      " n,t=struct.unpack('>I4s',d[p:p+8]);c=d[p+8:p+8+n];p+=12+n\n"
      " if t==b'IHDR': w,h,bd,ct=struct.unpack('>IIBB',c[:10])\n"
      " if t==b'IDAT': idat+=c\n"
      "raw=zlib.decompress(idat);bpp=len(raw)//h//w\n"
      "print(len(set(raw[i:i+bpp] for i in range(1,len(raw)-bpp,997))))\"");
  return r.exit_code == 0 ? std::stoi(r.output) : -1;
}

struct Rendered {
  std::string dom, console, page;
  int colours = -1;
};

/// Renders `html` in headless Chromium (no sandbox: tests run as root; no network: every host
/// resolves to nothing, so a fetch would fail on the console).
Rendered render(const TempDir& dir, const std::string& html) {
  const std::string flags =
      " --headless --no-sandbox --disable-gpu --user-data-dir=" + dir.file("profile") +
      " --host-resolver-rules='MAP * ~NOTFOUND' --enable-logging=stderr --v=0 ";
  Rendered r;
  r.page = readFile(html);
  const CommandResult dom =
      runCommand("(chromium" + flags + "--dump-dom file://" + html + " > " + dir.file("dom.html") +
                 " 2> " + dir.file("console.txt") + ")");
  EXPECT_EQ(dom.exit_code, 0) << dom.output;
  r.dom = readFile(dir.file("dom.html"));
  r.console = readFile(dir.file("console.txt"));
  runCommand("chromium" + flags + "--window-size=1100,2000 --screenshot=" + dir.file("shot.png") +
             " file://" + html);
  r.colours = distinctColours(dir.file("shot.png"));
  return r;
}

void expectCommonPage(const Rendered& r) {
  EXPECT_EQ(r.console.find("CONSOLE"), std::string::npos) << r.console;
  EXPECT_EQ(r.page.find("http:"), std::string::npos) << "no link to the network";
  EXPECT_EQ(r.page.find("https:"), std::string::npos);
  EXPECT_EQ(r.page.find(" src="), std::string::npos) << "nothing loaded from elsewhere";
  EXPECT_NE(r.dom.find("id=\"map-svg\""), std::string::npos);
  EXPECT_NE(r.dom.find("id=\"heading-plot\""), std::string::npos);
  EXPECT_NE(r.dom.find("id=\"position-plot\""), std::string::npos);
  EXPECT_NE(r.dom.find("id=\"compass-plot\""), std::string::npos);
  EXPECT_NE(r.dom.find("id=\"scores-table\""), std::string::npos);
  EXPECT_GE(count(r.dom, "class=\"err\""), 2u);  // the heading and the position error lines
  EXPECT_GT(r.colours, 20) << "the screenshot looks blank";
}

TEST(Report, GivenTheMonacoSampleWithItsMapWhenRenderedByChromiumThenEveryLayerIsDrawn) {
  TempDir dir;
  const std::string map = dir.file("m.gpkg"), drive = dir.file("d.csv"), html = dir.file("r.html");
  ASSERT_TRUE(monacoMapAndSample(map, drive));
  const CommandResult run = runCommand(navigator() + " run --quiet --drive " + drive + " --map " +
                                       map + " --gps-outage 600:1200 --out " + dir.file("t.csv") +
                                       " --route-out " + dir.file("r.csv") + " --report " + html);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Rendered r = render(dir, html);
  expectCommonPage(r);
  EXPECT_GT(dataCount(r.dom, "road"), 500);            // Monaco's roads around the drive
  EXPECT_GE(count(r.dom, "class=\"track gps\""), 1u);  // the estimate, by source
  EXPECT_GE(count(r.dom, "class=\"track map\""), 1u);
  EXPECT_EQ(count(r.dom, "class=\"truth\""), 1u);   // the simulator's truth
  EXPECT_GE(count(r.dom, "class=\"route\""), 1u);   // the matched route
  EXPECT_EQ(count(r.dom, "class=\"outage\""), 1u);  // the 10-minute outage
  EXPECT_GT(dataCount(r.dom, "fix"), 1000);
  EXPECT_GT(dataCount(r.dom, "fix withheld"), 500);
  EXPECT_EQ(count(r.dom, "<ellipse class=\"ellipse"), 2u);           // start and end
  EXPECT_NE(r.dom.find("id=\"summary-table\""), std::string::npos);  // the run's counters
}

TEST(Report, GivenTheRav4LogWithoutAMapWhenRenderedByChromiumThenTheTracksAndPlotsAreDrawn) {
  TempDir dir;
  const std::string html = dir.file("r.html"), track = dir.file("t.csv");
  ASSERT_EQ(runCommand(navigator() + " run --quiet --drive " + dataPath("rav4_i280.csv") +
                       " --gps-outage 20:50 --out " + track)
                .exit_code,
            0);
  const CommandResult rep =
      runCommand(navigator() + " report --drive " + dataPath("rav4_i280.csv") + " --track " +
                 track + " --outage 20:50 --out " + html);
  ASSERT_EQ(rep.exit_code, 0) << rep.output;
  const Rendered r = render(dir, html);
  expectCommonPage(r);
  EXPECT_EQ(count(r.dom, "class=\"road\""), 0u);  // no map
  EXPECT_GE(count(r.dom, "class=\"track gps\""), 1u);
  EXPECT_EQ(count(r.dom, "class=\"truth\""), 1u);
  EXPECT_GT(dataCount(r.dom, "reading"), 500);                       // the real compass's readings
  EXPECT_EQ(r.dom.find("id=\"summary-table\""), std::string::npos);  // no --summary given
  // (issue 25) the compass was never calibrated: its start ellipse only, no "estimate" at the end
  EXPECT_EQ(count(r.dom, "<ellipse class=\"ellipse"), 1u);
  // the outage's rows are dead reckoning, drawn as such
  EXPECT_GE(count(r.dom, "class=\"track dr\""), 1u);
  // the dashed truth is drawn over the track, not under it
  EXPECT_LT(r.dom.find("id=\"track\""), r.dom.find("id=\"truth\""));
  // the refused-measurements strip has the plots' time axis
  const std::size_t strip = r.dom.find("id=\"status-strip\"");
  ASSERT_NE(strip, std::string::npos);
  EXPECT_NE(r.dom.find("class=\"tick\"", r.dom.find("GPS withheld", strip)), std::string::npos);
}

TEST(Report, GivenARunSummaryWithAnOutageWhenRenderedThenItsRowsAreReadableNotRawJson) {
  TempDir dir;
  const std::string html = dir.file("r.html"), track = dir.file("t.csv"),
                    summary = dir.file("s.json");
  // (In a subshell: runCommand sends the whole command's stderr to its output.)
  ASSERT_EQ(runCommand("(" + navigator() + " run --quiet --json --date 2018-08-02 --drive " +
                       dataPath("rav4_i280.csv") + " --gps-outage 20:50 --out " + track + " > " +
                       summary + " 2> /dev/null)")
                .exit_code,
            0);
  const CommandResult rep =
      runCommand(navigator() + " report --drive " + dataPath("rav4_i280.csv") + " --track " +
                 track + " --summary " + summary + " --out " + html);
  ASSERT_EQ(rep.exit_code, 0) << rep.output;
  const std::string page = readFile(html);
  EXPECT_NE(page.find("truth.outages[0].end_error_m"), std::string::npos);
  EXPECT_EQ(page.find("[{&quot;"), std::string::npos);  // no raw JSON array in a cell
  EXPECT_EQ(page.find("e+0"), std::string::npos);       // distance_m is 1007.0, not 1.007e+03
}

TEST(Report, GivenABrokenTrackWhenReportedThenExit2NamesTheFileAndNoPageIsWritten) {
  TempDir dir;
  const std::string track = dir.write("t.csv", "time_s,lat_deg,lon_deg,heading_deg\n1,x,2,3\n");
  const CommandResult r = runCommand(navigator() + " report --drive " + dataPath("rav4_i280.csv") +
                                     " --track " + track + " --out " + dir.file("r.html"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(track + ":2:"), std::string::npos) << r.output;
  EXPECT_EQ(runCommand("ls " + dir.path()).output, "t.csv\n");
}

}  // namespace
}  // namespace nav::test

namespace nav::test {
namespace {

/// The match report's own sections, and none of the drive report's (issue 25).
void expectMatchPage(const Rendered& r) {
  EXPECT_EQ(r.console.find("CONSOLE"), std::string::npos) << r.console;
  EXPECT_EQ(r.page.find("http:"), std::string::npos) << "no link to the network";
  EXPECT_NE(r.dom.find("id=\"map-svg\""), std::string::npos);
  for (const char* id : {"distance-plot", "confidence-plot", "candidates-plot", "summary-table"}) {
    EXPECT_NE(r.dom.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  }
  // no empty section of the drive report: no heading, compass, calibration or refused strip
  for (const char* id : {"heading-plot", "compass-plot", "status-strip", "bias-plot"}) {
    EXPECT_EQ(r.dom.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  }
  EXPECT_EQ(r.page.find("No truth in the input"), std::string::npos);
  EXPECT_EQ(r.page.find("9.46685e+08"), std::string::npos);  // times as ISO, not raw seconds
  EXPECT_NE(r.page.find(", from 20"), std::string::npos);    // the plots' first fix, ISO
  EXPECT_GT(r.colours, 20) << "the screenshot looks blank";
}

TEST(Report, GivenAMatchedTraceWhenMatchWritesAReportThenItIsTheMatchersOwnPage) {
  TempDir dir;
  const std::string map = dir.file("k.gpkg"), html = dir.file("m.html");
  ASSERT_TRUE(kubickaMap(map));
  const std::string base = navigator() + " match --quiet --map " + map + " --gps " +
                           dataPath("kubicka/00000000.gpx") + " --route-out " + dir.file("r.csv");
  // GIVEN a GPX without truth
  const CommandResult r = runCommand(base + " --report " + html);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Rendered plain = render(dir, html);
  expectMatchPage(plain);
  EXPECT_GT(dataCount(plain.page, "road"), 500);
  EXPECT_EQ(dataCount(plain.page, "fix"), 1500);
  EXPECT_GT(dataCount(plain.page, "snapped"), 1400);
  EXPECT_GE(count(plain.page, "class=\"route\""), 1u);
  EXPECT_EQ(plain.page.find("Missed and extra"), std::string::npos);  // no truth: no section
  // GIVEN the true route with its first 20 segments turned round (driven the other way): 20
  // segments missed, the 20 matched ones extra
  std::ifstream in(dataPath("kubicka/gt_route_nodes.csv"));
  std::ostringstream gt;
  std::string line;
  std::getline(in, line);
  gt << line << "\n";
  for (int i = 0; std::getline(in, line); ++i) {
    if (i < 20) {
      std::stringstream ss(line);
      std::string seq, arc, from, to;
      std::getline(ss, seq, ',');
      std::getline(ss, arc, ',');
      std::getline(ss, from, ',');
      std::getline(ss, to, ',');
      line = seq + "," + arc + "," + to + "," + from;
    }
    gt << line << "\n";
  }
  const std::string truth = dir.write("gt.csv", gt.str()), html2 = dir.file("m2.html");
  const CommandResult t = runCommand(base + " --report " + html2 + " --gt-route " + truth);
  ASSERT_EQ(t.exit_code, 0) << t.output;
  const Rendered judged = render(dir, html2);
  expectMatchPage(judged);
  EXPECT_NE(judged.page.find("Missed and extra stretches"), std::string::npos);
  EXPECT_NE(judged.dom.find("id=\"stretches-table\""), std::string::npos);
  EXPECT_GE(count(judged.page, "class=\"missed\""), 1u);
  EXPECT_GE(count(judged.page, "class=\"extra\""), 1u);
  EXPECT_NE(judged.page.find("<td>missed 1</td>"), std::string::npos);
  // --gt-route draws on the report: without one it is a usage error
  EXPECT_EQ(runCommand(base + " --gt-route " + truth).exit_code, 2);
}

}  // namespace
}  // namespace nav::test
