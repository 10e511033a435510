// Reading input files safely and writing output files atomically.
//
// Input: only regular files are read (a FIFO must not block a loader, a directory or a
// device like /dev/zero is refused with a message), and never more than a limit given by
// the caller, checked before the content is read.
//
// Output: a file is written to a temporary file in the same directory (a fresh name,
// created exclusively, so that nothing planted there, a symbolic link above all, is
// followed), flushed, checked, synced and then renamed over the target, and the directory
// synced, so that the target holds either its old content or the complete new one, never a
// truncated mix; a failed write is an error naming the target, and the temporary file is
// removed.  A target that exists and is not a regular file (a directory, a device such as
// /dev/null or /dev/full, a FIFO) is refused: a rename would replace the node itself.
//
// The temporary files alive in the process are listed where a signal handler can reach
// them: installTemporaryCleanup() makes SIGINT, SIGTERM and SIGHUP remove them before the
// process ends as the signal would end it, and removeTemporaries() (async-signal-safe) is
// for the handlers that a command installs itself.
//
// sameFile tells whether two paths name one file (device and inode), for the commands that
// refuse to write over one of their own inputs.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <streambuf>
#include <stdexcept>
#include <string>
#include <vector>

namespace walker::io {

/// A file that cannot be used as input.  what() is "<path>: " + why().
class ReadError : public std::runtime_error {
 public:
  enum class Kind {
    unreadable,  ///< missing, no permission, not a regular file, or a read error
    too_large,   ///< larger than the caller's limit (size() says how large)
  };
  ReadError(std::string path, Kind kind, std::string why, std::uintmax_t size = 0);
  const std::string& path() const { return path_; }
  Kind kind() const { return kind_; }
  /// e.g. "it is a FIFO, not a regular file", "No such file or directory".
  const std::string& why() const { return why_; }
  std::uintmax_t size() const { return size_; }

 private:
  std::string path_;
  Kind kind_;
  std::string why_;
  std::uintmax_t size_;
};

/// The whole content of the regular file at `path` (symbolic links are followed), at most
/// `max_bytes` long.  Opens without blocking (a FIFO is refused, not waited on), checks
/// the type and size before reading and reads no more than max_bytes + 1 bytes.  Throws
/// ReadError.
std::string readRegularFile(const std::string& path, std::uintmax_t max_bytes);

/// A write that failed; the message names the file and the reason.
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An output file written atomically (see the top of this file).  Create it only once
/// every input has been read: creating it never touches the target, commit() replaces the
/// target, and destroying it uncommitted leaves the target as it was.
class AtomicFile {
 public:
  /// Creates the temporary file beside `target`.  Throws WriteError naming the target if
  /// it exists and is not a regular file, or nothing can be created in its directory.
  explicit AtomicFile(std::filesystem::path target);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  /// Discards the temporary file unless committed.
  ~AtomicFile();

  /// The stream to write to (the temporary file, through its descriptor: the name is not
  /// opened a second time).
  std::ostream& stream() { return out_; }
  const std::filesystem::path& target() const { return target_; }
  /// Where the bytes go until commit(): the temporary file.
  const std::filesystem::path& temporary() const { return temp_; }
  /// False once a write to the stream failed (the disk is full, say).  Call it right
  /// after writing: the first failure it sees keeps errno for commit()'s message.
  bool good();

  /// Flushes, checks, syncs and renames into place.  Throws WriteError naming the target
  /// (and removes the temporary file) if any of it failed.  Once only.
  void commit();
  /// Removes the temporary file; the target is left as it was.  Idempotent.
  void discard();

 private:
  /// Writes through a file descriptor and keeps the errno of the first failed write.
  class Buffer : public std::streambuf {
   public:
    int fd = -1;
    int error = 0;
    Buffer() { setp(data_, data_ + sizeof data_); }
    bool drain();  ///< writes what is buffered; false (error set) on failure
   protected:
    int_type overflow(int_type c) override;
    int sync() override { return drain() ? 0 : -1; }
    std::streamsize xsputn(const char* s, std::streamsize n) override;

   private:
    char data_[1 << 16];
  };
  [[noreturn]] void fail(const std::string& what, int error);
  std::filesystem::path target_, temp_;
  bool open_ = false;
  int slot_ = -1;  ///< its entry in the list of temporaries, -1 when not listed
  int error_ = 0;  ///< errno when good() first saw the stream fail
  Buffer buf_;
  std::ostream out_{&buf_};
};

/// Removes every temporary file of a live AtomicFile.  Async-signal-safe.
void removeTemporaries() noexcept;
/// Installs handlers for SIGINT, SIGTERM and SIGHUP that remove the temporaries and then
/// end the process as the signal would have (the default action, re-raised).  Call it once
/// at the start of main; a command with its own handlers calls removeTemporaries() itself.
/// Also ignores SIGXFSZ, so that a write past a file-size limit fails with EFBIG, a
/// WriteError like a full disk, instead of killing the process.
void installTemporaryCleanup();

/// Writes `content` to `target` through an AtomicFile.  Throws WriteError.
void writeFileAtomically(const std::filesystem::path& target, const std::string& content);

/// True when both paths exist and name the same file (device and inode, links followed).
bool sameFile(const std::filesystem::path& a, const std::filesystem::path& b);
/// Throws std::invalid_argument "<command>: the output OUT is the input IN (give another
/// output file)" when `output` is one of `inputs` (sameFile); no prefix for an empty
/// command.
void refuseOverwritingInputs(const std::filesystem::path& output,
                             const std::vector<std::filesystem::path>& inputs,
                             const std::string& command);

/// An exclusive lock on an output directory, held while the object lives: flock on
/// DIR/.walker.lock, which holds the pid and the command of the holder.  The kernel
/// releases it when the process ends however it ends, so a stale file is harmless.
class DirectoryLock {
 public:
  /// Locks `dir` (created if missing) for `command`.  Throws WriteError "DIR is in use:
  /// COMMAND (pid N) is writing into it" when another process holds the lock.
  DirectoryLock(const std::filesystem::path& dir, const std::string& command);
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;
  ~DirectoryLock();

 private:
  int fd_ = -1;
};

/// A fresh directory of this process only (mkdtemp, mode 0700) inside `parent`, for a
/// program that writes files by name (gnuplot): nothing can be planted in it.  Removed with
/// what is left in it when the object goes.
class PrivateDirectory {
 public:
  /// Throws WriteError naming `parent` if the directory cannot be made.
  explicit PrivateDirectory(const std::filesystem::path& parent);
  PrivateDirectory(const PrivateDirectory&) = delete;
  PrivateDirectory& operator=(const PrivateDirectory&) = delete;
  ~PrivateDirectory();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// Renames `from` over `target` (same file system) and syncs the directory: the last step
/// of a file made elsewhere.  Refuses, like AtomicFile, a target that exists and is not a
/// regular file (a symbolic link there is replaced, never followed).  Throws WriteError.
void moveIntoPlace(const std::filesystem::path& from, const std::filesystem::path& target);

/// Creates `dir` (and its parents) if missing and checks that a file can be created in
/// it (a probe file, removed again), for commands that write their results only after a
/// long run.  Throws WriteError "cannot write into DIR: ...".
void ensureWritableDirectory(const std::filesystem::path& dir);

}  // namespace walker::io
