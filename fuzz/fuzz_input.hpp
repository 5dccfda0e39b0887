#pragma once
// Support for the libFuzzer harnesses: every reader of the navigator reads a file by its path,
// so each input is written to one temporary file per process (named with the extension the
// reader expects) and read back through the real reader. A reader may refuse the input with
// nav::InputError (the clear error a user gets, exit status 2); anything else that escapes, and
// every crash, leak, hang or undefined behaviour the sanitizers see, is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "nav/core/input_error.hpp"

namespace nav::fuzz {

/// The input as a file named `...<suffix>`; the same path on every call of one process.
inline const std::string& inputFile(const std::uint8_t* data, std::size_t size,
                                    const char* suffix) {
  static const std::string path =
      "/tmp/nav_fuzz_" + std::to_string(static_cast<long>(::getpid())) + suffix;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

/// Runs `read` on the input file; a refusal by InputError is a correct answer.
template <class Read>
int readInput(const std::uint8_t* data, std::size_t size, const char* suffix, Read read) {
  const std::string& path = inputFile(data, size, suffix);
  try {
    read(path);
  } catch (const InputError&) {
  }
  return 0;
}

}  // namespace nav::fuzz
