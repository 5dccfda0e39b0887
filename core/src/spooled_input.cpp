#include "nav/core/spooled_input.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "nav/core/input_error.hpp"
#include "nav/core/line_input.hpp"
#include "nav/core/stop_request.hpp"

namespace nav {
namespace {

[[noreturn]] void failOn(const std::string& path, const std::string& what) {
  throw InputError(path, 0, what + ": " + std::strerror(errno));
}

/// Copies everything readable from `in` to `out`, at most SpooledInput::kMaxBytes; a signal
/// (stopRequested) ends it.
void copyAll(int in, int out, const std::string& name) {
  char buf[1 << 16];
  std::uint64_t copied = 0;
  while (true) {
    if (stopRequested()) throw InputError(name, 0, "interrupted while reading the input");
    const ssize_t n = ::read(in, buf, sizeof(buf));
    if (n == 0) return;
    if (n < 0) {
      if (errno == EINTR) continue;
      failOn(name, "cannot read the input");
    }
    for (ssize_t done = 0; done < n;) {
      const ssize_t w = ::write(out, buf + done, static_cast<std::size_t>(n - done));
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) failOn(name, "cannot copy the input to a temporary file");
      done += w;
    }
    copied += static_cast<std::uint64_t>(n);
    if (copied > SpooledInput::kMaxBytes) {
      throw InputError(name, 0,
                       "more than 8 GiB through a pipe: not a drive log (give a file to read "
                       "longer drives)");
    }
  }
}

}  // namespace

SpooledInput::SpooledInput(const std::string& path) : name_(path), read_path_(path) {
  std::error_code ec;
  if (!isStdStream(path) && std::filesystem::is_regular_file(path, ec)) return;
  const int in = isStdStream(path) ? STDIN_FILENO : ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (in < 0) failOn(path, "cannot open the file");
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/navigator-input-XXXXXX";
  fd_ = ::mkostemp(pattern.data(), O_CLOEXEC);
  if (fd_ < 0) {
    if (in != STDIN_FILENO) ::close(in);
    failOn(path, "cannot create a temporary file in " + pattern.substr(0, pattern.rfind('/')));
  }
  ::unlink(pattern.c_str());  // anonymous from now on: gone when the process ends
  try {
    copyAll(in, fd_, path);
  } catch (...) {
    if (in != STDIN_FILENO) ::close(in);
    ::close(fd_);
    fd_ = -1;
    throw;
  }
  if (in != STDIN_FILENO) ::close(in);
  read_path_ = "/proc/self/fd/" + std::to_string(fd_);
}

SpooledInput::~SpooledInput() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace nav
