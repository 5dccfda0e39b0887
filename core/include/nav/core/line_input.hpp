#pragma once
/// @file line_input.hpp
/// Reads a text file line by line, plain or gzip-compressed (told apart by its first bytes,
/// not its name): recorded drives are large and compress about 3:1. Every text reader of the
/// project reads through it, so every one refuses a line longer than kMaxLineBytes (a file
/// that is not text, or hostile) with its line number, in bounded memory.

#include <cstddef>
#include <cstdint>
#include <string>

namespace nav {

class LineInput {
 public:
  /// No line of any input the project reads is near this long.
  static constexpr std::size_t kMaxLineBytes = 1u << 20;

  /// Opens `path`. Throws InputError (line 0) if it cannot be opened.
  explicit LineInput(const std::string& path);
  ~LineInput();
  LineInput(const LineInput&) = delete;
  LineInput& operator=(const LineInput&) = delete;

  /// Reads the next line without its '\n'. False at the end; throws InputError on a read error
  /// (a truncated or corrupt gzip stream included) and on a line over kMaxLineBytes.
  bool getline(std::string& line);
  /// The 1-based number of the line getline() returned last.
  std::size_t lineNumber() const { return line_number_; }
  /// Bytes of the file consumed so far (compressed bytes for gzip), for progress.
  std::uint64_t bytesRead() const;
  /// Size of the file on disk.
  std::uint64_t fileSize() const { return file_size_; }

 private:
  std::string path_;
  void* file_ = nullptr;  ///< gzFile; zlib reads plain files through as they are
  std::uint64_t file_size_ = 0;
  std::size_t line_number_ = 0;
  char buffer_[4096];
};

}  // namespace nav
