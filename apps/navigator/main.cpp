// navigator: command-line front end of the positioning engine.
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

#include "args.hpp"
#include "commands.hpp"
#include "nav/core/input_error.hpp"
#include "nav/core/output_file.hpp"
#include "version.hpp"

namespace nav::cli {
namespace {

constexpr const char* kMainHelp =
    "navigator - car positioning engine: heading Kalman filter (gyro + compass), dead\n"
    "reckoning, map matching and GPS correction.\n"
    "\n"
    "Usage: navigator COMMAND [OPTIONS]\n"
    "\n"
    "Commands:\n"
    "  import    build a road map (GeoPackage) from OpenStreetMap\n"
    "  inspect   summarise a drive log, a map or a GPS trace\n"
    "  run       replay a recorded drive through the engine\n"
    "  match     map-match a plain GPS trace\n"
    "  eval      score results against ground truth\n"
    "  simulate  make a drive log with ground truth\n"
    "  live      run the engine on live input: gpsd, an NMEA stream, sensor rows\n"
    "  report    one offline HTML page of a run: map, errors, compass, calibration, scores\n"
    "  batch     run or match every drive of a folder on N threads sharing one map\n"
    "  perturb   apply named faults (GPS jumps, outages, stuck sensors...) to a drive log\n"
    "\n"
    "Run 'navigator COMMAND --help' for a command's options.\n"
    "Options: --help, --version\n"
    "Exit status: 0 success, 1 failure, 2 bad usage or invalid input, 130 / 143 / 129\n"
    "interrupted by SIGINT (Ctrl-C) / SIGTERM / SIGHUP (no output is left half-written).\n";

}  // namespace

void summaryToStandardErrorIfStreamed(const std::vector<std::string>& outputs) {
  for (const std::string& o : outputs) {
    if (o != "-") continue;
    std::cout.flush();
    std::fflush(stdout);
    ::dup2(STDERR_FILENO, STDOUT_FILENO);
    return;
  }
}

using CommandFn = int (*)(const Argv&);

/// The subcommand called `name`, or null.
CommandFn commandNamed(const std::string& name) {
  struct Command {
    const char* name;
    CommandFn run;
  };
  static constexpr Command kCommands[] = {
      {"inspect", runInspect}, {"run", runRun},       {"import", runImport},
      {"match", runMatch},     {"eval", runEval},     {"simulate", runSimulate},
      {"live", runLive},       {"report", runReport}, {"batch", runBatch},
      {"perturb", runPerturb},
  };
  for (const Command& c : kCommands) {
    if (name == c.name) return c.run;
  }
  return nullptr;
}

}  // namespace nav::cli

int main(int argc, char** argv) {
  using namespace nav::cli;
  if (argc < 2) {
    std::cerr << kMainHelp;
    return 2;
  }
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    std::cout << kMainHelp;
    return 0;
  }
  if (cmd == "--version") {
    std::cout << "navigator " << NAVIGATOR_VERSION << '\n';
    return 0;
  }
  const Argv rest(argv + 2, argv + argc);
  installInterruptHandler();
  try {
    if (auto* command = commandNamed(cmd)) return command(rest);
    std::cerr << "navigator: unknown command '" << cmd << "' (see navigator --help)\n";
    return 2;
  } catch (const UsageError& e) {
    // Usage errors name their command already ("navigator run: ...").
    const std::string what = e.what();
    std::cerr << (what.rfind("navigator", 0) == 0 ? "" : "navigator: ") << what << '\n';
    return 2;
  } catch (const nav::InputError& e) {
    std::cerr << "navigator: " << e.what() << '\n';
    return interrupted() ? interruptedExitStatus() : 2;  // a read or query a signal stopped
  } catch (const std::exception& e) {
    std::cerr << "navigator: " << e.what() << '\n';
    return 1;
  }
}
