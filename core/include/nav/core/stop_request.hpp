#pragma once
/// @file stop_request.hpp
/// A request to stop long work, set from a signal handler and read by the libraries' long
/// loops (a map query, spooling standard input): they end with an error instead of running on.

namespace nav {

/// Asks every long loop to stop. Async-signal-safe.
void requestStop();
/// Whether requestStop() was called.
bool stopRequested();

}  // namespace nav
