#pragma once
/// @file output_file.hpp
/// Output files that appear whole or not at all, and never destroy an input.
///
/// A regular-file target (or one that does not exist yet) is written to a fresh temporary file
/// beside it, created exclusively (`mkostemp`: `O_CREAT | O_EXCL`, so a symlink planted at a
/// temporary name is never followed), given the permissions a new file would get, fsynced,
/// renamed onto the target and the folder fsynced. A symlink target is resolved and the file it
/// points to is replaced; the link stays. A target that is not a regular file (`-` for standard
/// output, a FIFO, a character device such as /dev/stdout or /dev/null) is written directly:
/// streamed outputs cannot be staged.
///
/// Every temporary file in the process is registered, so that removeTemporaryFiles() (async
/// signal safe) can delete them from a signal handler.

#include <memory>
#include <ostream>
#include <streambuf>
#include <string>
#include <vector>

namespace nav {

/// Who may read a finished output.
enum class FileAccess {
  kShared,   ///< 0666 minus the umask, as any new file (tracks, maps, routes)
  kPrivate,  ///< 0600: the owner only (state files: a car's last position)
};

class OutputFile {
 public:
  /// Opens the temporary file (or the stream). Throws InputError naming the target if it cannot.
  explicit OutputFile(std::string target_path, FileAccess access = FileAccess::kShared);
  /// Without commit(), removes the temporary file: the target is left as it was.
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// The stream to write to (the temporary file, or the target when streamed).
  std::ostream& stream() { return *out_; }
  /// Flushes and fsyncs; for a staged file renames it onto the target and fsyncs the folder.
  /// Throws InputError naming the target on a write error (the temporary file is removed).
  void commit();
  /// Closes the stream (for a writer that then reopens tempPath() by name, as SQLite does).
  void closeStream();

  const std::string& targetPath() const { return target_; }
  /// Where the data goes before commit(): the temporary file, or the target when streamed.
  const std::string& tempPath() const { return temp_; }
  /// True when the target is written directly (standard output, FIFO, device).
  bool streamed() const { return streamed_; }

 private:
  void openStaged(FileAccess access);
  void openStreamed();
  void discard();

  std::string target_;    ///< as the user gave it
  std::string resolved_;  ///< the file the rename replaces (symlinks followed)
  std::string temp_;
  int fd_ = -1;
  bool streamed_ = false;
  bool is_stdout_ = false;
  bool committed_ = false;
  std::unique_ptr<std::streambuf> buf_;  ///< owns fd_ (a stdio_filebuf)
  std::unique_ptr<std::ostream> out_;
};

/// The outputs of one command, staged together: nothing reaches a target until commitAll(),
/// which commits them in the order they were added once every one of them has been written.
/// Destroyed without commitAll() (an error, an interruption), it leaves every target as it was.
class OutputSet {
 public:
  OutputFile& add(const std::string& target_path, FileAccess access = FileAccess::kShared);
  void commitAll();

 private:
  std::vector<std::unique_ptr<OutputFile>> files_;
};

/// Refuses (throws InputError, exit status 2) an output that is one of the inputs or another
/// output: the same file by device and inode, through symlinks and hard links too. Outputs that
/// do not exist yet and streams ("-", FIFOs, devices) pass; inputs that do not exist are
/// ignored (their own reader reports them).
void refuseOutputOverInput(const std::vector<std::string>& inputs,
                           const std::vector<std::string>& outputs);

/// Deletes every temporary file this process has open (from a signal handler: async signal
/// safe). Returns how many it deleted.
int removeTemporaryFiles();

/// How many temporary files this process has open (for tests).
int openTemporaryFileCount();

}  // namespace nav
