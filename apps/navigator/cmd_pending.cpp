// Subcommands whose capability has not landed yet: they say so and exit 1, with no output.
#include <iostream>

#include "args.hpp"
#include "commands.hpp"

namespace nav::cli {
namespace {

int pending(const char* name, const char* what, const Argv& args) {
  const bool help = !args.empty() && (args[0] == "--help" || args[0] == "-h");
  (help ? std::cout : std::cerr)
      << "navigator " << name << ": " << what
      << "\nThis command is not implemented yet in this version; see README.md (Status).\n";
  return help ? 0 : 1;
}

}  // namespace

int runSimulate(const Argv& a) {
  return pending("simulate",
                 "navigator simulate --map MAP.gpkg --out DRIVE.csv --duration S --seed N: makes a "
                 "drive log with ground truth",
                 a);
}

}  // namespace nav::cli
