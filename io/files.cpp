#include <walker/io/files.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace walker::io {

namespace fs = std::filesystem;

namespace {

/// Closes a file descriptor when it goes out of scope.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

std::string kindOfFile(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

}  // namespace

ReadError::ReadError(std::string path, Kind kind, std::string why, std::uintmax_t size)
    : std::runtime_error(path + ": " + why),
      path_(std::move(path)),
      kind_(kind),
      why_(std::move(why)),
      size_(size) {}

std::string readRegularFile(const std::string& path, std::uintmax_t max_bytes) {
  using Kind = ReadError::Kind;
  // O_NONBLOCK: opening a FIFO (or a device) must not wait for a writer.
  Fd f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC)};
  if (f.fd < 0) throw ReadError(path, Kind::unreadable, std::strerror(errno));
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) throw ReadError(path, Kind::unreadable, std::strerror(errno));
  if (!S_ISREG(st.st_mode)) {
    const std::string kind = kindOfFile(st.st_mode);
    throw ReadError(path, Kind::unreadable,
                    kind == "not a regular file" ? kind : "it is " + kind + ", not a regular file");
  }
  const auto size = static_cast<std::uintmax_t>(st.st_size);
  auto tooLarge = [&](std::uintmax_t n) {
    return ReadError(path, Kind::too_large,
                     "it has " + std::to_string(n) + " bytes, more than the limit of " +
                         std::to_string(max_bytes) + " bytes",
                     n);
  };
  if (size > max_bytes) throw tooLarge(size);
  // Read at most max_bytes + 1 bytes: a file that grows while it is read is caught too.
  std::string out;
  out.reserve(static_cast<std::size_t>(size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(f.fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw ReadError(path, Kind::unreadable, std::strerror(errno));
    }
    if (n == 0) break;
    out.append(buf, static_cast<std::size_t>(n));
    if (out.size() > max_bytes) throw tooLarge(out.size());
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// AtomicFile

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)) {
  struct stat st {};
  if (::stat(target_.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) fail("it is a directory", 0);
    in_place_ = !S_ISREG(st.st_mode);
  }
  if (in_place_) {
    // A device or a FIFO: written where it is (a rename would replace the node itself).
    temp_ = target_;
    out_.open(temp_, std::ios::binary | std::ios::out);
    if (!out_) fail("cannot open it for writing", errno);
    open_ = true;
    return;
  }
  // A unique name beside the target (same file system, so that rename is atomic),
  // created exclusively with the usual permissions (0666 less the umask).
  static std::atomic<unsigned> counter{0};
  const fs::path dir = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  std::string base = target_.filename().string();
  if (base.size() > 200) base.resize(200);
  for (int attempt = 0;; ++attempt) {
    temp_ = dir / ("." + base + ".tmp" + std::to_string(::getpid()) + "." +
                   std::to_string(counter.fetch_add(1)));
    const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      break;
    }
    const int error = errno;
    if (error != EEXIST || attempt > 100) {
      temp_.clear();
      fail("cannot create a file in " + dir.string(), error);
    }
  }
  open_ = true;
  out_.open(temp_, std::ios::binary | std::ios::out | std::ios::trunc);
  if (!out_) fail("cannot open the temporary file " + temp_.string(), errno);
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::discard() {
  if (!open_) return;
  open_ = false;
  if (out_.is_open()) out_.close();
  if (!in_place_ && !temp_.empty()) ::unlink(temp_.c_str());
}

void AtomicFile::fail(const std::string& what, int error) {
  discard();
  throw WriteError("cannot write " + target_.string() + ": " + what +
                   (error ? std::string(": ") + std::strerror(error) : std::string()));
}

bool AtomicFile::good() {
  if (!out_ && error_ == 0) error_ = errno ? errno : EIO;
  return static_cast<bool>(out_);
}

void AtomicFile::commit() {
  if (!open_) throw WriteError("cannot write " + target_.string() + ": already committed or discarded");
  if (!good()) fail("a write failed", error_);
  errno = 0;
  out_.flush();
  if (!out_) fail("a write failed", errno ? errno : EIO);
  out_.close();
  if (out_.fail()) fail("closing it failed", errno ? errno : EIO);
  if (in_place_) {
    open_ = false;
    return;
  }
  // Sync before the rename: a crash must not leave an empty file under the target's name.
  {
    Fd f{::open(temp_.c_str(), O_RDONLY | O_CLOEXEC)};
    if (f.fd < 0 || ::fsync(f.fd) != 0) fail("syncing it failed", errno);
  }
  if (::rename(temp_.c_str(), target_.c_str()) != 0) fail("renaming the temporary file failed", errno);
  open_ = false;
}

void writeFileAtomically(const fs::path& target, const std::string& content) {
  AtomicFile f(target);
  f.stream() << content;
  f.commit();
}

void ensureWritableDirectory(const fs::path& dir) {
  const std::string prefix = "cannot write into " + dir.string() + ": ";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw WriteError(prefix + "cannot create it: " + ec.message());
  if (!fs::is_directory(dir, ec)) throw WriteError(prefix + "it is not a directory");
  try {
    AtomicFile probe(dir / ".walker-write-probe");
    probe.discard();
  } catch (const WriteError& e) {
    throw WriteError(prefix + e.what());
  }
}

}  // namespace walker::io
