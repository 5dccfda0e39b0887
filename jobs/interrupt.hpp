#pragma once
/// @file interrupt.hpp
/// The interrupt state of every command and job: SIGINT, SIGTERM and SIGHUP.

namespace nav::cli {

/// Installs the handler of SIGINT, SIGTERM and SIGHUP: the first one sets interrupted(), which
/// long loops poll (they stop at the next sample, and the uncommitted outputs remove their
/// temporary files as the command returns), and nav::requestStop() for the libraries' long
/// queries; a second one removes every temporary file at once and ends the process with
/// interruptedExitStatus().
void installInterruptHandler();
bool interrupted();

/// 128 + the signal's number: 130 for SIGINT, 143 for SIGTERM, 129 for SIGHUP.
int interruptedExitStatus();

}  // namespace nav::cli
