// Reading input files safely and writing output files atomically.
//
// Input: only regular files are read (a FIFO must not block a loader, a directory or a
// device like /dev/zero is refused with a message), and never more than a limit given by
// the caller, checked before the content is read.
//
// Output: a file is written to a temporary file in the same directory, flushed, checked,
// synced and then renamed over the target, so that the target holds either its old
// content or the complete new one, never a truncated mix; a failed write is an error
// naming the target, and the temporary file is removed.  A target that exists and is not
// a regular file (a character device such as /dev/null or /dev/full, a FIFO such as a
// shell's process substitution) cannot be replaced by a rename: it is written in place,
// checked all the same.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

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
  /// it is a directory or nothing can be created in its directory.
  explicit AtomicFile(std::filesystem::path target);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  /// Discards the temporary file unless committed.
  ~AtomicFile();

  /// The stream to write to (the temporary file, or the target when written in place).
  std::ostream& stream() { return out_; }
  const std::filesystem::path& target() const { return target_; }
  /// Where the bytes go until commit(): the temporary file, or the target itself.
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
  [[noreturn]] void fail(const std::string& what, int error);
  std::filesystem::path target_, temp_;
  bool in_place_ = false;
  bool open_ = false;
  int error_ = 0;  ///< errno when good() first saw the stream fail
  std::ofstream out_;
};

/// Writes `content` to `target` through an AtomicFile.  Throws WriteError.
void writeFileAtomically(const std::filesystem::path& target, const std::string& content);

/// Creates `dir` (and its parents) if missing and checks that a file can be created in
/// it (a probe file, removed again), for commands that write their results only after a
/// long run.  Throws WriteError "cannot write into DIR: ...".
void ensureWritableDirectory(const std::filesystem::path& dir);

}  // namespace walker::io
