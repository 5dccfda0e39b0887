#include "nav/core/line_input.hpp"

#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "nav/core/input_error.hpp"

namespace nav {

LineInput::LineInput(const std::string& path) : path_(path) {
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) {
    throw InputError(path, 0, "cannot open the file: " + std::string(std::strerror(errno)));
  }
  gzbuffer(f, 1 << 17);
  file_ = f;
  std::error_code ec;
  file_size_ = std::filesystem::file_size(path, ec);
  if (ec) file_size_ = 0;
}

LineInput::~LineInput() {
  if (file_) gzclose(static_cast<gzFile>(file_));
}

bool LineInput::getline(std::string& line) {
  line.clear();
  ++line_number_;
  auto* f = static_cast<gzFile>(file_);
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
  const auto off = gzoffset(static_cast<gzFile>(file_));
  return off < 0 ? file_size_ : static_cast<std::uint64_t>(off);
}

}  // namespace nav
