#include "live_sources.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <thread>

#include "nav/core/input_error.hpp"
#include "nav/core/line_input.hpp"
#include "nav/gps/trace.hpp"

namespace nav::cli {
namespace {

/// Sets O_NONBLOCK; returns the descriptor's flags before.
int setNonBlocking(int fd) {
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags | O_NONBLOCK);
  return flags;
}

constexpr std::size_t kMaxLine = LineInput::kMaxLineBytes;

class GpsdSource final : public GpsSource {
 public:
  GpsdSource(int fd, std::string address) : fd_(fd), address_(std::move(address)) {}
  ~GpsdSource() override { ::close(fd_); }
  int fd() const override { return fd_; }
  bool readFixes(std::vector<GpsFix>& fixes) override {
    lines_.clear();
    const bool more = buffer_.read(fd_, lines_);
    counts_.overlong = buffer_.overlong();
    for (const std::string& l : lines_) {
      ++counts_.lines;
      GpsFix f;
      if (!gpsdReportToFix(l, hdop_, f, counts_)) continue;
      if (f.time_s == last_time_s_) continue;  // gpsd repeats a fix in one cycle
      last_time_s_ = f.time_s;
      ++counts_.fixes;
      fixes.push_back(f);
    }
    return more;
  }
  const GpsSourceCounts& counts() const override { return counts_; }
  std::string describe() const override { return "gpsd at " + address_; }

 private:
  int fd_;
  std::string address_;
  LineBuffer buffer_;
  std::vector<std::string> lines_;
  GpsSourceCounts counts_;
  double hdop_ = kNaN;
  double last_time_s_ = kNaN;
};

class NmeaSource final : public GpsSource {
 public:
  NmeaSource(int fd, std::string path, int flags_before, bool regular_file)
      : fd_(fd),
        path_(std::move(path)),
        flags_before_(flags_before),
        regular_file_(regular_file),
        stream_(kHeldEpochs) {}
  ~NmeaSource() override {
    if (fd_ != STDIN_FILENO) {
      ::close(fd_);
    } else if (flags_before_ >= 0) {
      ::fcntl(fd_, F_SETFL, flags_before_);  // the next reader of the pipe reads as before
    }
  }
  bool realTime() const override { return !regular_file_; }
  int fd() const override { return fd_; }
  bool readFixes(std::vector<GpsFix>& fixes) override {
    lines_.clear();
    const bool more = buffer_.read(fd_, lines_);
    counts_.overlong = buffer_.overlong();
    for (const std::string& l : lines_) {
      ++counts_.lines;
      stream_.push(l);
    }
    if (!more) stream_.finish();
    take(fixes);
    return more;
  }
  void idle(std::vector<GpsFix>& fixes) override {
    stream_.endOfBurst();
    take(fixes);
  }
  const GpsSourceCounts& counts() const override { return counts_; }
  std::string describe() const override { return "NMEA from " + path_; }

 private:
  /// Undated epochs held for an RMC's date before they go out timed by the time of day.
  static constexpr std::size_t kHeldEpochs = 3;
  void take(std::vector<GpsFix>& fixes) {
    GpsFix f;
    while (stream_.pop(f)) {
      ++counts_.fixes;
      fixes.push_back(f);
    }
    counts_.no_fix = stream_.counts().no_fix;
    counts_.skipped = stream_.counts().not_nmea + stream_.counts().bad_checksum;
  }
  int fd_;
  std::string path_;
  int flags_before_;
  bool regular_file_;
  LineBuffer buffer_;
  std::vector<std::string> lines_;
  gps::NmeaStream stream_;
  GpsSourceCounts counts_;
};

}  // namespace

bool LineBuffer::read(int fd, std::vector<std::string>& lines) {
  char buf[8192];
  // At most this much per call: a flood cannot grow memory or hold off a signal; poll() says
  // the rest is there.
  for (std::size_t taken = 0; taken < kMaxBytesPerRead; taken += sizeof(buf)) {
    const ssize_t n = ::read(fd, buf, sizeof(buf));
    if (n == 0) {
      if (!pending_.empty() && !discarding_) lines.push_back(std::move(pending_));
      pending_.clear();
      return false;
    }
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) return true;
      return false;  // a broken connection ends the input like an end of file
    }
    std::size_t start = 0;
    for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
      if (buf[i] != '\n') continue;
      if (!discarding_) {
        pending_.append(buf + start, i - start);
        lines.push_back(std::move(pending_));
      }
      pending_.clear();
      discarding_ = false;
      start = i + 1;
    }
    if (!discarding_) pending_.append(buf + start, static_cast<std::size_t>(n) - start);
    if (pending_.size() > kMaxLine) {  // not a line of any protocol here: skipped to its end
      pending_.clear();
      discarding_ = true;
      ++overlong_;
    }
  }
  return true;
}

namespace {

double jsonNumber(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : kNaN;
}

/// A TPV report with a 2D or 3D fix to a fix.
bool tpvToFix(const nlohmann::json& j, double hdop, GpsFix& fix, GpsSourceCounts& c) {
  const double mode = jsonNumber(j, "mode");
  if (!(mode >= 2.0) || !j.contains("time") || !j["time"].is_string()) {
    ++c.no_fix;
    return false;
  }
  fix = GpsFix{};
  fix.time_s = gps::parseIsoTime(j["time"].get<std::string>());
  fix.lat_deg = jsonNumber(j, "lat");
  fix.lon_deg = jsonNumber(j, "lon");
  if (mode >= 3.0) {
    fix.alt_m = jsonNumber(j, "altHAE");
    if (!std::isfinite(fix.alt_m)) fix.alt_m = jsonNumber(j, "alt");
  }
  fix.speed_mps = jsonNumber(j, "speed");
  fix.course_deg = jsonNumber(j, "track");
  fix.hdop = hdop;
  if (!std::isfinite(fix.time_s) || !(std::abs(fix.lat_deg) <= 90.0) ||
      !(std::abs(fix.lon_deg) <= 180.0)) {
    ++c.skipped;  // no time, or a position off the globe
    return false;
  }
  return true;
}

}  // namespace

bool gpsdReportToFix(const std::string& line, double& hdop, GpsFix& fix, GpsSourceCounts& c) {
  const nlohmann::json j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("class") || !j["class"].is_string()) {
    ++c.skipped;
    return false;
  }
  const std::string cls = j["class"].get<std::string>();
  if (cls == "SKY") {
    // An HDOP of 0 or below is none (gpsd before a solution); an absurd one is kept, for the
    // engine to refuse the fixes it comes with (plausibility.hpp).
    if (const double h = jsonNumber(j, "hdop"); std::isfinite(h)) hdop = h > 0.0 ? h : kNaN;
    return false;
  }
  return cls == "TPV" && tpvToFix(j, hdop, fix, c);
}

namespace {

/// One attempt to connect to `host`:`port`; -1 and `err` set on failure.
int tryConnect(const std::string& host, const std::string& port, int& err, std::string& why) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (const int e = ::getaddrinfo(host.c_str(), port.c_str(), &hints, &found); e != 0) {
    why = ::gai_strerror(e);
    err = -1;
    return -1;
  }
  int fd = -1;
  for (addrinfo* a = found; a && fd < 0; a = a->ai_next) {
    fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    if (::connect(fd, a->ai_addr, a->ai_addrlen) != 0) {
      err = errno;
      why = std::strerror(errno);
      ::close(fd);
      fd = -1;
    }
  }
  ::freeaddrinfo(found);
  return fd;
}

}  // namespace

std::unique_ptr<GpsSource> connectGpsd(const std::string& host_port, double wait_s) {
  std::string host = host_port, port = "2947";
  if (const auto colon = host_port.rfind(':'); colon != std::string::npos) {
    host = host_port.substr(0, colon);
    port = host_port.substr(colon + 1);
  }
  if (host.empty()) host = "127.0.0.1";
  // gpsd may start after us (at boot, in a test): a refused connection is tried again.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  int fd = -1, err = 0;
  std::string why;
  while ((fd = tryConnect(host, port, err, why)) < 0) {
    if (err != ECONNREFUSED || std::chrono::steady_clock::now() >= give_up) {
      throw InputError(host_port, 0, "cannot connect to gpsd: " + why);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  static const char kWatch[] = "?WATCH={\"enable\":true,\"json\":true};\n";
  if (::send(fd, kWatch, sizeof(kWatch) - 1, MSG_NOSIGNAL) < 0) {
    ::close(fd);
    throw InputError(host_port, 0, std::string("gpsd: ") + std::strerror(errno));
  }
  setNonBlocking(fd);
  return std::make_unique<GpsdSource>(fd, host + ":" + port);
}

std::unique_ptr<GpsSource> openNmeaStream(const std::string& path) {
  const int fd =
      isStdStream(path) ? STDIN_FILENO : ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) throw InputError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  struct stat st {};
  const bool regular = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    if (fd != STDIN_FILENO) ::close(fd);
    throw InputError(path, 0, "is a folder, not an NMEA stream");
  }
  const int flags = setNonBlocking(fd);
  return std::make_unique<NmeaSource>(fd, path, flags, regular);
}

// ---- the sensors' thread ----

struct SensorThread::Shared {
  std::mutex mutex;
  std::deque<DriveLogRow> rows;
  bool ended = false;
  bool has_gyro = false;
  std::exception_ptr error;
  int pipe_fds[2] = {-1, -1};
  void wake() {
    const char c = 1;
    [[maybe_unused]] const ssize_t n = ::write(pipe_fds[1], &c, 1);
  }
};

SensorThread::SensorThread(const std::string& path) : shared_(std::make_shared<Shared>()) {
  if (::pipe2(shared_->pipe_fds, O_CLOEXEC | O_NONBLOCK) != 0) {
    throw InputError(path, 0, std::string("cannot make a pipe: ") + std::strerror(errno));
  }
  // The thread owns a reference: it may outlive this object while blocked on a read.
  std::thread([s = shared_, path] {
    try {
      DriveLogReader reader(path);
      {
        const std::lock_guard<std::mutex> lock(s->mutex);
        s->has_gyro = reader.hasColumn(DriveColumn::kYawRate);
      }
      DriveLogRow row;
      while (reader.next(row)) {
        const std::lock_guard<std::mutex> lock(s->mutex);
        s->rows.push_back(row);
        if (s->rows.size() == 1) s->wake();
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(s->mutex);
      s->error = std::current_exception();
    }
    const std::lock_guard<std::mutex> lock(s->mutex);
    s->ended = true;
    s->wake();
  }).detach();
}

SensorThread::~SensorThread() = default;

int SensorThread::wakeFd() const { return shared_->pipe_fds[0]; }

bool SensorThread::take(std::vector<DriveLogRow>& rows) {
  char drain[256];
  while (::read(shared_->pipe_fds[0], drain, sizeof(drain)) > 0) {
  }
  const std::lock_guard<std::mutex> lock(shared_->mutex);
  rows.insert(rows.end(), shared_->rows.begin(), shared_->rows.end());
  shared_->rows.clear();
  if (shared_->error) std::rethrow_exception(shared_->error);
  return !shared_->ended;
}

bool SensorThread::hasGyro() const {
  const std::lock_guard<std::mutex> lock(shared_->mutex);
  return shared_->has_gyro;
}

}  // namespace nav::cli
