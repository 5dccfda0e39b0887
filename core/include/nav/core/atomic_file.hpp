#pragma once
/// @file atomic_file.hpp
/// An output file that appears only when complete: written to a temporary name beside the
/// target and renamed at commit(). Destroyed without commit(), it removes the temporary.

#include <fstream>
#include <string>

namespace nav {

class AtomicOutputFile {
 public:
  /// Opens a temporary file in the target's folder. Throws InputError if it cannot.
  explicit AtomicOutputFile(std::string target_path);
  ~AtomicOutputFile();
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  std::ofstream& stream() { return out_; }
  /// Flushes, closes and renames onto the target. Throws InputError on a write error.
  void commit();
  const std::string& targetPath() const { return target_; }
  const std::string& tempPath() const { return temp_; }

 private:
  std::string target_;
  std::string temp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace nav
