#include "nav/core/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "nav/core/input_error.hpp"

namespace nav {

AtomicOutputFile::AtomicOutputFile(std::string target_path)
    : target_(std::move(target_path)),
      temp_(target_ + ".tmp" + std::to_string(static_cast<long>(::getpid()))) {
  out_.open(temp_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out_) {
    throw InputError(target_, 0, "cannot write the file: " + std::string(std::strerror(errno)));
  }
}

AtomicOutputFile::~AtomicOutputFile() {
  if (!committed_) {
    out_.close();
    std::remove(temp_.c_str());
  }
}

void AtomicOutputFile::commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok || out_.fail()) {
    std::remove(temp_.c_str());
    committed_ = true;
    throw InputError(target_, 0, "write error");
  }
  if (std::rename(temp_.c_str(), target_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(temp_.c_str());
    committed_ = true;
    throw InputError(target_, 0, "cannot rename the finished file into place: " + why);
  }
  committed_ = true;
}

}  // namespace nav
