#pragma once
/// @file spooled_input.hpp
/// An input that a command must read twice (`run` looks ahead for the first GPS fix before it
/// replays the drive) although it arrives through a pipe, a FIFO or standard input (`-`).
///
/// A regular file is used in place. Anything else is read once, to its end, into an anonymous
/// temporary file (created in $TMPDIR, or /tmp, and unlinked at once, so nothing is left behind
/// even when the process is killed); readers then open it as often as they like through
/// /proc/self/fd. Error messages keep naming the input as the user gave it. The copy is bounded
/// (kMaxBytes: `yes | navigator run --drive -` cannot fill the disk) and a signal stops it.

#include <cstdint>
#include <string>

namespace nav {

class SpooledInput {
 public:
  /// At most this much is copied (8 GiB: a day at 100 Hz is under 1 GiB).
  static constexpr std::uint64_t kMaxBytes = 8ull << 30;

  /// Throws InputError naming `path` if it cannot be opened or read.
  explicit SpooledInput(const std::string& path);
  ~SpooledInput();
  SpooledInput(const SpooledInput&) = delete;
  SpooledInput& operator=(const SpooledInput&) = delete;

  /// The path to open: `path` itself, or the temporary copy.
  const std::string& readPath() const { return read_path_; }
  /// The name to show in messages: `path` as given.
  const std::string& name() const { return name_; }
  /// True if the input was copied (it was not a regular file).
  bool spooled() const { return fd_ >= 0; }

 private:
  std::string name_;
  std::string read_path_;
  int fd_ = -1;
};

}  // namespace nav
