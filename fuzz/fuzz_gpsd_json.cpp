// libFuzzer: gpsd's JSON as `navigator live --gpsd` reads it: the bytes through the line buffer
// (a pipe, read in bounded chunks, an over-long line skipped) and every line through the report
// parser. A fix it hands on must be on the globe with a finite time; its HDOP and accuracy, when
// given, positive.
#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "live_sources.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  int fds[2];
  if (::pipe2(fds, O_NONBLOCK | O_CLOEXEC) != 0) return 0;
  nav::cli::LineBuffer buffer;
  std::vector<std::string> lines;
  std::size_t written = 0;
  bool open = true;
  while (open) {
    if (written < size) {
      const ssize_t n = ::write(fds[1], data + written, size - written);
      if (n > 0) written += static_cast<std::size_t>(n);
    }
    if (written == size && fds[1] >= 0) {
      ::close(fds[1]);
      fds[1] = -1;
    }
    open = buffer.read(fds[0], lines);
  }
  ::close(fds[0]);
  double hdop = NAN;
  nav::cli::GpsSourceCounts counts;
  for (const std::string& line : lines) {
    nav::GpsFix f;
    if (!nav::cli::gpsdReportToFix(line, hdop, f, counts)) continue;
    if (!std::isfinite(f.time_s) || !(std::abs(f.lat_deg) <= 90.0) ||
        !(std::abs(f.lon_deg) <= 180.0)) {
      std::abort();
    }
    if (f.hdop <= 0.0 || f.acc_m <= 0.0) std::abort();
  }
  return 0;
}
