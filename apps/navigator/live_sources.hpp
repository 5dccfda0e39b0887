#pragma once
// navigator live: where the samples come from. A GPS source is a file descriptor the main loop
// polls and a parser that turns what it reads into fixes: gpsd's JSON (TPV/SKY) over its TCP
// socket, or an NMEA stream (tty, pty, FIFO, file or standard input). The car's sensors come as
// drive-log rows from a stream read by a thread of their own (a blocking reader; the main loop
// is woken through a pipe).
#include <cstddef>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "nav/core/drive_log.hpp"
#include "nav/core/samples.hpp"
#include "nav/gps/nmea_stream.hpp"

namespace nav::cli {

/// Lines from a non-blocking file descriptor, split as they arrive.
class LineBuffer {
 public:
  /// At most this many bytes are read per call.
  static constexpr std::size_t kMaxBytesPerRead = 64 * 1024;
  /// Reads what is available (at most kMaxBytesPerRead); appends complete lines to `lines`.
  /// A line longer than LineInput::kMaxLineBytes is skipped to its end and counted. False at
  /// the end of the input.
  bool read(int fd, std::vector<std::string>& lines);
  /// Lines skipped as too long.
  std::size_t overlong() const { return overlong_; }

 private:
  std::string pending_;
  bool discarding_ = false;
  std::size_t overlong_ = 0;
};

/// What a GPS source counted, for the summary.
struct GpsSourceCounts {
  std::size_t lines = 0;     ///< lines read
  std::size_t fixes = 0;     ///< fixes handed on
  std::size_t no_fix = 0;    ///< reports without a 2D/3D fix
  std::size_t skipped = 0;   ///< lines not understood (JSON of no interest, broken lines)
  std::size_t overlong = 0;  ///< lines over the length limit, skipped unread
  /// Counts of an earlier connection added in (gpsd connected to again).
  GpsSourceCounts& operator+=(const GpsSourceCounts& o) {
    lines += o.lines;
    fixes += o.fixes;
    no_fix += o.no_fix;
    skipped += o.skipped;
    overlong += o.overlong;
    return *this;
  }
};

class GpsSource {
 public:
  virtual ~GpsSource() = default;
  /// The descriptor to poll for reading.
  virtual int fd() const = 0;
  /// Reads what is there; appends complete fixes. False at the end of the input.
  virtual bool readFixes(std::vector<GpsFix>& fixes) = 0;
  /// Nothing arrived for a while: a receiver's burst is over (NMEA closes its epoch).
  virtual void idle(std::vector<GpsFix>& fixes) { (void)fixes; }
  /// What this connection counted (the summary adds `carried`).
  virtual const GpsSourceCounts& counts() const = 0;
  /// Counts of the connections before this one, added to counts() by the summary.
  GpsSourceCounts carried;
  virtual std::string describe() const = 0;
  /// Whether the samples come as they happen (a receiver, gpsd), not from a file read as fast
  /// as it can be: only then is a latency worth measuring.
  virtual bool realTime() const { return true; }
};

/// Connects to gpsd at "HOST:PORT" (PORT defaults to 2947) and asks for JSON reports; a refused
/// connection is tried again for up to `wait_s`. Throws InputError naming the address when it
/// cannot connect.
std::unique_ptr<GpsSource> connectGpsd(const std::string& host_port, double wait_s);
/// Opens an NMEA stream (`-`: standard input). Throws InputError when it cannot be opened.
std::unique_ptr<GpsSource> openNmeaStream(const std::string& path);

/// One gpsd JSON report: a fix for a TPV with mode >= 2 (hdop from the last SKY), else nothing.
/// Exposed for tests and the benchmark.
bool gpsdReportToFix(const std::string& line, double& hdop, GpsFix& fix, GpsSourceCounts& c);

/// The sensors' drive-log rows, read by a thread from PATH (`-`: standard input).
class SensorThread {
 public:
  explicit SensorThread(const std::string& path);
  ~SensorThread();
  SensorThread(const SensorThread&) = delete;
  SensorThread& operator=(const SensorThread&) = delete;

  /// Readable when rows are waiting (or the stream ended): poll it.
  int wakeFd() const;
  /// Moves the waiting rows into `rows`. False once the stream has ended and every row was
  /// taken; rethrows the reader's InputError (a broken row) in the caller's thread.
  bool take(std::vector<DriveLogRow>& rows);
  /// Whether the header has a yaw_rate_dps column (valid once the first row was taken).
  bool hasGyro() const;

 private:
  struct Shared;
  std::shared_ptr<Shared> shared_;
};

}  // namespace nav::cli
