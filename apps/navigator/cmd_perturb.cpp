// navigator perturb: named faults applied to a drive log, reproducibly from a seed.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "args.hpp"
#include "commands.hpp"
#include "nav/core/drive_log.hpp"
#include "nav/core/output_file.hpp"
#include "nav/sim/drive_faults.hpp"
#include "progress.hpp"

namespace nav::cli {
namespace {

constexpr const char* kHelp =
    "Usage: navigator perturb --drive DRIVE.csv --out OUT.csv --fault SPEC [--fault SPEC ...]\n"
    "                         [--seed N]\n"
    "\n"
    "Copies a drive log with faults a real car and receiver have, for evaluating how a\n"
    "positioning engine copes: the same log, faults and seed give the same output, byte for\n"
    "byte. Times are seconds from the log's first row; offsets in metres are applied on the\n"
    "WGS84 ellipsoid, toward a bearing drawn from the seed unless BEARING_DEG is given. The\n"
    "truth columns are copied as they are. Unknown columns and comments are not copied.\n"
    "\n"
    "Faults:\n";

std::vector<sim::DriveFault> parseFaults(const Args& args) {
  std::vector<sim::DriveFault> faults;
  for (const std::string& text : args.values("fault")) {
    try {
      faults.push_back(sim::parseDriveFault(text));
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("option --fault: ") + e.what());
    }
  }
  if (faults.empty()) throw UsageError("give at least one --fault (see --help)");
  return faults;
}

/// The input's columns (in the format's order) and those the faults add.
std::vector<DriveColumn> outputColumns(const DriveLogReader& reader,
                                       const std::vector<sim::DriveFault>& faults) {
  std::vector<bool> want(kDriveColumnCount, false);
  for (std::size_t c = 0; c < kDriveColumnCount; ++c) {
    want[c] = reader.hasColumn(static_cast<DriveColumn>(c));
  }
  for (const sim::DriveFault& f : faults) {
    for (DriveColumn c : sim::columnsAddedBy(f)) want[static_cast<std::size_t>(c)] = true;
  }
  std::vector<DriveColumn> columns;
  for (std::size_t c = 0; c < kDriveColumnCount; ++c) {
    if (want[c]) columns.push_back(static_cast<DriveColumn>(c));
  }
  return columns;
}

std::string describe(const std::vector<sim::DriveFault>& faults, std::uint64_t seed) {
  std::string s = "perturbed by navigator perturb, seed " + std::to_string(seed) + ":";
  for (const sim::DriveFault& f : faults) s += " " + f.text;
  return s;
}

}  // namespace

int runPerturb(const Argv& argv) {
  Args args("perturb",
            {{"drive", "DRIVE.csv",
              "drive log to perturb (CSV v1, plain or gzip, - for stdin); required"},
             {"out", "OUT.csv", "perturbed drive log to write (- for stdout); required"},
             {"fault", "SPEC", "a fault (the list above), applied in the order given", true},
             {"seed", "N", "random seed for bearings and correlated errors (default 1)"},
             {"quiet", "", "no progress line"}},
            argv);
  if (args.helpRequested()) {
    std::cout << kHelp << sim::driveFaultHelp() << '\n' << args.optionsHelp();
    return 0;
  }
  const std::string in_path = args.required("drive");
  const std::string out_path = args.required("out");
  const std::vector<sim::DriveFault> faults = parseFaults(args);
  const double seed_value = args.number("seed").value_or(1.0);
  if (!(seed_value >= 0.0) || seed_value != std::floor(seed_value) || seed_value > 9e15) {
    throw UsageError("option --seed must be a whole number from 0");
  }
  const auto seed = static_cast<std::uint64_t>(seed_value);
  refuseOutputOverInput({in_path}, {out_path});

  DriveLogReader reader(in_path);
  OutputSet outputs;  // the whole log, or nothing
  DriveLogWriter writer(outputs.add(out_path).stream(), outputColumns(reader, faults),
                        DriveLogWriter::Precision::kExact, {describe(faults, seed)});
  sim::DrivePerturber perturber(faults, seed);
  Progress progress("navigator perturb", args.has("quiet") || out_path == "-");
  DriveLogRow row;
  std::size_t rows = 0;
  while (reader.next(row)) {
    perturber.apply(row);
    writer.write(row);
    if ((++rows & 0x3FFF) == 0) {
      if (interrupted()) return interruptedExitStatus();
      progress.update(static_cast<double>(reader.bytesRead()) /
                      static_cast<double>(std::max<std::uint64_t>(reader.fileSize(), 1)));
    }
  }
  progress.done();
  outputs.commitAll();
  summaryToStandardErrorIfStreamed({out_path});
  std::printf("navigator perturb: %s -> %s, %zu rows, seed %llu\n", in_path.c_str(),
              out_path.c_str(), rows, static_cast<unsigned long long>(seed));
  for (std::size_t i = 0; i < faults.size(); ++i) {
    std::printf("  %s: %zu rows changed\n", faults[i].text.c_str(), perturber.changedRows()[i]);
  }
  if (!reader.unknownColumns().empty()) {
    std::fprintf(stderr, "navigator perturb: %s: unknown columns not copied:", in_path.c_str());
    for (const auto& c : reader.unknownColumns()) std::fprintf(stderr, " %s", c.c_str());
    std::fprintf(stderr, "\n");
  }
  for (const std::string& f : perturber.faultsWithoutEffect()) {
    std::fprintf(stderr, "navigator perturb: warning: fault %s changed nothing in this log\n",
                 f.c_str());
  }
  return 0;
}

}  // namespace nav::cli
