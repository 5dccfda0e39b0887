#include "nav/core/line_input.hpp"

#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "nav/core/input_error.hpp"

namespace nav {

LineInput::LineInput(const std::string& path) : LineInput(path, path) {}

LineInput::LineInput(const std::string& path, const std::string& display_name)
    : path_(display_name) {
  gzFile f = nullptr;
  if (isStdStream(path)) {
    // A duplicate, so that gzclose leaves the process's standard input open.
    const int fd = ::dup(STDIN_FILENO);
    if (fd >= 0) f = gzdopen(fd, "rb");
    if (!f && fd >= 0) ::close(fd);
  } else {
    f = gzopen(path.c_str(), "rb");
  }
  if (!f) {
    throw InputError(display_name, 0, "cannot open the file: " + std::string(std::strerror(errno)));
  }
  gzbuffer(f, 1 << 17);
  file_.reset(f);
  std::error_code ec;
  if (!isStdStream(path) && std::filesystem::is_regular_file(path, ec)) {
    file_size_ = std::filesystem::file_size(path, ec);
    if (ec) file_size_ = 0;
  }
}

void LineInput::GzClose::operator()(void* gz_file) const { gzclose(static_cast<gzFile>(gz_file)); }

LineInput::~LineInput() = default;

void LineInput::ungetLine(std::string line) {
  pushed_back_ = std::move(line);
  --line_number_;
}

bool LineInput::getline(std::string& line) {
  line.clear();
  ++line_number_;
  if (pushed_back_) {
    line = std::move(*pushed_back_);
    pushed_back_.reset();
    return true;
  }
  auto* f = static_cast<gzFile>(file_.get());
  while (true) {
    if (!gzgets(f, buffer_, sizeof(buffer_))) {
      int err = Z_OK;
      const char* msg = gzerror(f, &err);
      if (err != Z_OK && err != Z_BUF_ERROR)
        throw InputError(path_, 0, std::string("read error: ") + msg);
      if (err == Z_BUF_ERROR)
        throw InputError(path_, 0, "the gzip stream ends early (truncated file)");
      return !line.empty();
    }
    const std::size_t n = std::strlen(buffer_);
    // gzgets stops at a newline, a full buffer or the end: a string shorter than that ends
    // at a NUL byte it read (which would not advance the line, /dev/zero spinning for ever).
    if ((n == 0 || (n < sizeof(buffer_) - 1 && buffer_[n - 1] != '\n')) && !gzeof(f)) {
      throw InputError(path_, line_number_, "a NUL byte: not a text file");
    }
    if (n > 0 && buffer_[n - 1] == '\n') {
      line.append(buffer_, n - 1);
      return true;
    }
    line.append(buffer_, n);  // a long line: read on
    if (line.size() > kMaxLineBytes) {
      throw InputError(path_, line_number_,
                       "the line is longer than 1 MiB: not a text file of this kind");
    }
  }
}

std::uint64_t LineInput::bytesRead() const {
  const auto off = gzoffset(static_cast<gzFile>(file_.get()));
  return off < 0 ? file_size_ : static_cast<std::uint64_t>(off);
}

}  // namespace nav
