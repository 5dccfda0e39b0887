// navigator inspect FILE: summary of a drive log (maps and GPS traces come with their issues).
#include <cstdio>
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "nav/core/drive_log.hpp"
#include "nav/core/drive_log_summary.hpp"
#include "nav/core/input_error.hpp"

namespace nav::cli {
namespace {

constexpr const char* kHelp =
    "Usage: navigator inspect FILE [--gap-s S]\n"
    "\n"
    "Summarises a drive log (CSV v1): duration, each sensor with its sample count and mean\n"
    "rate, gaps longer than --gap-s per sensor, and counts of implausible samples.\n"
    "A structurally bad file is refused with exit status 2 and its line number.\n"
    "\n";

void printSummary(const std::string& path, const DriveLogReader& reader, const DriveLogSummary& s) {
  std::printf("drive log: %s\n", path.c_str());
  std::printf("rows: %zu\n", s.rows());
  std::printf("duration: %.3f s (time_s %.3f to %.3f)\n", s.durationS(), s.firstTimeS(),
              s.firstTimeS() + s.durationS());
  std::printf("sensors:\n");
  for (std::size_t i = 0; i < kDriveSensorCount; ++i) {
    const auto id = static_cast<DriveSensor>(i);
    const SensorStats& st = s.sensor(id);
    if (st.count == 0) {
      std::printf("  %-9s none\n", driveSensorName(id));
      continue;
    }
    std::printf("  %-9s %8zu samples  %8.2f Hz  %.3f..%.3f s  gaps>%.1fs: %zu", driveSensorName(id),
                st.count, st.meanRateHz(), st.first_s, st.last_s, s.gapThresholdS(), st.gaps);
    if (st.gaps > 0) std::printf(" (longest %.2f s)", st.longest_gap_s);
    std::printf("\n");
    for (const SampleGap& g : st.first_gaps) {
      std::printf("            gap of %.2f s after %.3f s\n", g.length_s, g.start_s);
    }
  }
  const AnomalyCounts& a = s.anomalies();
  std::printf(
      "anomalies: %zu (yaw rate %zu, compass %zu, speed %zu, odometer %zu, reverse %zu, "
      "gps %zu)\n",
      a.total(), a.yaw_rate, a.compass, a.speed, a.odometer, a.reverse, a.gps);
  if (a.time_repeats > 0) std::printf("rows sharing the previous time_s: %zu\n", a.time_repeats);
  if (!reader.unknownColumns().empty()) {
    std::printf("ignored columns:");
    for (const auto& c : reader.unknownColumns()) std::printf(" %s", c.c_str());
    std::printf("\n");
  }
}

}  // namespace

int runInspect(const Argv& argv) {
  Args args("inspect", {{"gap-s", "S", "report gaps longer than S seconds (default 1)"}}, argv);
  if (args.helpRequested()) {
    std::cout << kHelp << args.optionsHelp();
    return 0;
  }
  if (args.positional().size() != 1) {
    throw UsageError("inspect takes one FILE (see navigator inspect --help)");
  }
  const std::string path = args.positional()[0];
  const double gap_s = args.number("gap-s").value_or(1.0);
  if (gap_s <= 0.0) throw UsageError("option --gap-s must be positive");

  DriveLogReader reader(path);
  if (!reader.unknownColumns().empty()) {
    std::cerr << "navigator: " << path << ": ignoring unknown columns:";
    for (const auto& c : reader.unknownColumns()) std::cerr << ' ' << c;
    std::cerr << '\n';
  }
  DriveLogSummary summary(gap_s);
  DriveLogRow row;
  while (reader.next(row)) {
    summary.add(row);
    if (interrupted()) return kExitInterrupted;
  }
  printSummary(path, reader, summary);
  return 0;
}

}  // namespace nav::cli
