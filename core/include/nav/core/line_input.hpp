#pragma once
/// @file line_input.hpp
/// Reads a text file line by line, plain or gzip-compressed (told apart by its first bytes,
/// not its name): recorded drives are large and compress about 3:1. Every text reader of the
/// project reads through it, so every one refuses a line longer than kMaxLineBytes (a file
/// that is not text, or hostile) with its line number, in bounded memory.
///
/// The path `-` is standard input. A file is read once, front to back: pipes, FIFOs and
/// `/dev/stdin` work. A reader that must look at the start to pick a format pushes the line
/// back (ungetLine) instead of reopening the file.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace nav {

class LineInput {
 public:
  /// No line of any input the project reads is near this long.
  static constexpr std::size_t kMaxLineBytes = 1u << 20;

  /// Opens `path` (`-`: standard input). Throws InputError (line 0) if it cannot be opened.
  explicit LineInput(const std::string& path);
  /// Opens `path` but names the input `display_name` in messages (a spooled copy, say).
  LineInput(const std::string& path, const std::string& display_name);
  ~LineInput();
  LineInput(LineInput&& other) = default;
  LineInput& operator=(LineInput&&) = delete;
  LineInput(const LineInput&) = delete;
  LineInput& operator=(const LineInput&) = delete;

  /// Reads the next line without its '\n'. False at the end; throws InputError on a read error
  /// (a truncated or corrupt gzip stream included) and on a line over kMaxLineBytes.
  bool getline(std::string& line);
  /// Gives `line` back: the next getline() returns it again, with the same line number.
  void ungetLine(std::string line);
  /// The 1-based number of the line getline() returned last.
  std::size_t lineNumber() const { return line_number_; }
  /// Bytes of the file consumed so far (compressed bytes for gzip), for progress.
  std::uint64_t bytesRead() const;
  /// Size of the file on disk (0 for a pipe, a FIFO or standard input).
  std::uint64_t fileSize() const { return file_size_; }
  /// The name the input was opened with (`-` for standard input).
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  struct GzClose {
    void operator()(void* gz_file) const;
  };
  std::unique_ptr<void, GzClose> file_;  ///< gzFile; zlib reads plain files through as they are
  std::uint64_t file_size_ = 0;
  std::size_t line_number_ = 0;
  std::optional<std::string> pushed_back_;
  char buffer_[4096];
};

/// True for `-` (standard input or output, by the project's convention).
inline bool isStdStream(const std::string& path) { return path == "-"; }

}  // namespace nav
