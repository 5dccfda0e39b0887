#include "nav/core/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <ext/stdio_filebuf.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>

#include "nav/core/input_error.hpp"

namespace nav {
namespace {

namespace fs = std::filesystem;

// ---- the registry of temporary files, readable from a signal handler ----

constexpr std::size_t kSlots = 64;
constexpr std::size_t kPathMax = 4096;

enum SlotState : int { kFree = 0, kFilling = 1, kLive = 2 };

struct Slot {
  std::atomic<int> state{kFree};
  std::array<char, kPathMax> path{};
};

std::array<Slot, kSlots>& slots() {
  static std::array<Slot, kSlots> s;
  return s;
}

/// Registers `path`; returns the slot or -1 when the path is too long or all slots are taken
/// (the file is then still removed by its owner, only not from a signal handler).
int registerTemporary(const std::string& path) {
  if (path.size() + 1 > kPathMax) return -1;
  for (std::size_t i = 0; i < kSlots; ++i) {
    Slot& s = slots()[i];
    int expected = kFree;
    if (!s.state.compare_exchange_strong(expected, kFilling)) continue;
    std::memcpy(s.path.data(), path.c_str(), path.size() + 1);
    s.state.store(kLive);
    return static_cast<int>(i);
  }
  return -1;
}

void unregisterTemporary(const std::string& path) {
  for (Slot& s : slots()) {
    if (s.state.load() == kLive && path == s.path.data()) {
      s.state.store(kFree);
      return;
    }
  }
}

mode_t sharedFileMode() {
  static const mode_t mode = [] {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    return static_cast<mode_t>(0666 & ~mask);
  }();
  return mode;
}

std::string errnoText() { return std::strerror(errno); }

using FdBuf = __gnu_cxx::stdio_filebuf<char>;

/// Closes the buffer and the descriptor it owns.
void closeBuffer(std::unique_ptr<std::streambuf>& buf) {
  if (buf) static_cast<FdBuf*>(buf.get())->close();
  buf.reset();
}

/// The file a write to `target` ends up in: symlinks followed, even when the last one dangles.
std::string resolveLinks(const std::string& target) {
  fs::path p = target;
  for (int hops = 0; hops < 40; ++hops) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec))) return p.string();
    fs::path next = fs::read_symlink(p, ec);
    if (ec) return p.string();
    p = next.is_absolute() ? next : p.parent_path() / next;
  }
  throw InputError(target, 0, "too many levels of symbolic links");
}

void fsyncFolder(const std::string& file) {
  fs::path dir = fs::path(file).parent_path();
  if (dir.empty()) dir = ".";
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // the rename happened; a folder we cannot open cannot be synced
  ::fsync(fd);
  ::close(fd);
}

void fsyncByName(const std::string& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

struct FileId {
  dev_t dev;
  ino_t ino;
  bool operator==(const FileId&) const = default;
};

/// The file `path` names (symlinks followed), if it exists and is a regular file.
std::optional<FileId> regularFileId(const std::string& path) {
  if (path == "-") return std::nullopt;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return std::nullopt;
  return FileId{st.st_dev, st.st_ino};
}

}  // namespace

// ---- OutputFile ----

OutputFile::OutputFile(std::string target_path, FileAccess access)
    : target_(std::move(target_path)) {
  if (target_.empty()) throw InputError("(empty path)", 0, "an output needs a file name");
  if (target_ == "-") {
    streamed_ = is_stdout_ = true;
    temp_ = target_;
    out_ = std::make_unique<std::ostream>(std::cout.rdbuf());
    return;
  }
  resolved_ = resolveLinks(target_);
  struct stat st {};
  if (::stat(resolved_.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    if (S_ISDIR(st.st_mode)) throw InputError(target_, 0, "is a folder, not a file");
    openStreamed();
  } else {
    openStaged(access);
  }
  buf_ = std::make_unique<FdBuf>(fd_, std::ios::out | std::ios::binary);
  out_ = std::make_unique<std::ostream>(buf_.get());
}

void OutputFile::openStreamed() {
  streamed_ = true;
  temp_ = resolved_;
  fd_ = ::open(resolved_.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  if (fd_ < 0) throw InputError(target_, 0, "cannot write to it: " + errnoText());
}

void OutputFile::openStaged(FileAccess access) {
  const fs::path r = resolved_;
  const fs::path dir = r.parent_path().empty() ? fs::path(".") : r.parent_path();
  std::string name = r.filename().string();
  name.insert(name.begin(), '.');
  name.append(".navtmp-XXXXXX");
  std::string templ = (dir / name).string();
  fd_ = ::mkostemp(templ.data(), O_CLOEXEC);  // O_CREAT | O_EXCL: never follows a planted link
  if (fd_ < 0) throw InputError(target_, 0, "cannot write the file: " + errnoText());
  temp_ = templ;
  registerTemporary(temp_);
  const mode_t mode = access == FileAccess::kPrivate ? mode_t{0600} : sharedFileMode();
  if (::fchmod(fd_, mode) != 0) {
    const std::string why = errnoText();
    discard();
    throw InputError(target_, 0, "cannot set the file's permissions: " + why);
  }
}

OutputFile::~OutputFile() {
  if (!committed_) discard();
}

void OutputFile::discard() {
  out_.reset();
  if (buf_) {
    closeBuffer(buf_);  // closes fd_
  } else if (fd_ >= 0) {
    ::close(fd_);
  }
  fd_ = -1;
  if (!streamed_ && !temp_.empty()) {
    ::unlink(temp_.c_str());
    unregisterTemporary(temp_);
  }
  committed_ = true;
}

void OutputFile::closeStream() {
  if (out_) out_->flush();
  const bool ok = !out_ || static_cast<bool>(*out_);
  if (!is_stdout_ && buf_) {
    if (fd_ >= 0) ::fsync(fd_);
    closeBuffer(buf_);
    fd_ = -1;
  }
  out_.reset();
  if (!ok) {
    discard();
    throw InputError(target_, 0, "write error");
  }
}

void OutputFile::commit() {
  if (committed_) return;
  bool ok = true;
  if (out_) {
    out_->flush();
    ok = static_cast<bool>(*out_);
  }
  if (ok && !is_stdout_ && fd_ >= 0 && ::fsync(fd_) != 0 && !streamed_) ok = false;
  if (!ok) {
    const std::string why = errno ? errnoText() : "write error";
    discard();
    throw InputError(target_, 0, "write error: " + why);
  }
  if (streamed_) {
    if (is_stdout_) std::cout.flush();
    discard();  // closes the stream; nothing to remove
    return;
  }
  closeStream();
  fsyncByName(temp_);  // a writer that wrote by name (SQLite) has not synced through fd_
  if (::rename(temp_.c_str(), resolved_.c_str()) != 0) {
    const std::string why = errnoText();
    discard();
    throw InputError(target_, 0, "cannot rename the finished file into place: " + why);
  }
  unregisterTemporary(temp_);
  committed_ = true;
  fsyncFolder(resolved_);
}

// ---- OutputSet ----

OutputFile& OutputSet::add(const std::string& target_path, FileAccess access) {
  files_.push_back(std::make_unique<OutputFile>(target_path, access));
  return *files_.back();
}

void OutputSet::commitAll() {
  // Flush and sync every file first, so a write error leaves every target untouched.
  for (auto& f : files_) {
    if (!f->streamed()) f->closeStream();
  }
  for (auto& f : files_) f->commit();
  files_.clear();
}

// ---- checks ----

namespace {
/// Two outputs that do not exist yet but name the same file (after resolving the folders).
void refuseSameNewPath(const std::string& out,
                       std::vector<std::pair<std::string, const std::string*>>& seen) {
  if (out == "-" || fs::exists(out)) return;  // streams; devices and FIFOs are written as they go
  std::error_code ec;
  const std::string where = fs::weakly_canonical(fs::absolute(out), ec).string();
  if (ec) return;
  for (const auto& [path, name] : seen) {
    if (path == where) {
      throw InputError(
          out, 0, "is the same file as another output, " + *name + ": refusing to write it twice");
    }
  }
  seen.emplace_back(where, &out);
}
}  // namespace

void refuseOutputOverInput(const std::vector<std::string>& inputs,
                           const std::vector<std::string>& outputs) {
  std::vector<std::pair<FileId, const std::string*>> seen;
  for (const std::string& in : inputs) {
    if (auto id = regularFileId(in)) seen.emplace_back(*id, &in);
  }
  const std::size_t n_inputs = seen.size();
  std::vector<std::pair<std::string, const std::string*>> new_paths;  // outputs not there yet
  for (const std::string& out : outputs) {
    const auto id = regularFileId(out);
    if (!id) {
      refuseSameNewPath(out, new_paths);
      continue;
    }
    for (std::size_t i = 0; i < seen.size(); ++i) {
      if (seen[i].first != *id) continue;
      const char* kind = i < n_inputs ? "the input " : "another output, ";
      throw InputError(out, 0,
                       std::string("is the same file as ") + kind + *seen[i].second +
                           ": refusing to overwrite it");
    }
    seen.emplace_back(*id, &out);
  }
}

int removeTemporaryFiles() {
  int n = 0;
  for (Slot& s : slots()) {
    if (s.state.load() != kLive) continue;
    if (::unlink(s.path.data()) == 0) ++n;
    s.state.store(kFree);
  }
  return n;
}

int openTemporaryFileCount() {
  int n = 0;
  for (const Slot& s : slots()) n += s.state.load() == kLive;
  return n;
}

}  // namespace nav
