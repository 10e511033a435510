#include <walker/io/files.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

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

namespace {

// The temporaries of live AtomicFiles, for the signal handlers: fixed storage, claimed and
// released with atomics, read by removeTemporaries() without locks or allocation.
constexpr int kSlots = 64;
constexpr std::size_t kPathMax = 4096;
struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being written, 2 holds a path
  char path[kPathMax];
};
Slot g_slots[kSlots];

int listTemporary(const std::string& path) {
  if (path.size() >= kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_slots[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
      g_slots[i].state.store(2);
      return i;
    }
  }
  return -1;  // more than kSlots at once: still removed by the destructor, not by a signal
}

void unlistTemporary(int slot) {
  if (slot >= 0) g_slots[slot].state.store(0);
}

/// 64 bits that another process cannot guess from the pid and the clock.
unsigned long long randomBits() {
  unsigned long long r = 0;
  Fd f{::open("/dev/urandom", O_RDONLY | O_CLOEXEC)};
  if (f.fd >= 0 && ::read(f.fd, &r, sizeof r) == static_cast<ssize_t>(sizeof r)) return r;
  static std::atomic<unsigned long long> counter{0};
  return (static_cast<unsigned long long>(::getpid()) << 32) ^ counter.fetch_add(0x9E3779B97F4A7C15ULL);
}

std::string hex(unsigned long long x) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", x);
  return buf;
}

extern "C" void removeTemporariesAndDie(int sig) {
  removeTemporaries();
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

}  // namespace

void removeTemporaries() noexcept {
  for (Slot& s : g_slots)
    if (s.state.load() == 2) ::unlink(s.path);
}

void installTemporaryCleanup() {
  struct sigaction sa {};
  sa.sa_handler = removeTemporariesAndDie;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
  // Past a file-size limit (ulimit -f) a write is an error with a message, not a core dump.
  ::signal(SIGXFSZ, SIG_IGN);
}

bool AtomicFile::Buffer::drain() {
  const char* p = pbase();
  std::size_t left = static_cast<std::size_t>(pptr() - pbase());
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (error == 0) error = errno;
      setp(data_, data_ + sizeof data_);  // drop it: the file is lost anyway
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  setp(data_, data_ + sizeof data_);
  return true;
}

AtomicFile::Buffer::int_type AtomicFile::Buffer::overflow(int_type c) {
  if (!drain()) return traits_type::eof();
  if (!traits_type::eq_int_type(c, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
  }
  return traits_type::not_eof(c);
}

std::streamsize AtomicFile::Buffer::xsputn(const char* s, std::streamsize n) {
  std::streamsize done = 0;
  while (done < n) {
    const std::streamsize room = epptr() - pptr();
    if (room == 0) {
      if (!drain()) return done;
      continue;
    }
    const std::streamsize k = std::min(room, n - done);
    std::memcpy(pptr(), s + done, static_cast<std::size_t>(k));
    pbump(static_cast<int>(k));
    done += k;
  }
  return done;
}

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)) {
  // An existing target must be a regular file: a rename would replace a device or a FIFO
  // (as root, /dev/full itself), and writing one in place could block or go nowhere.
  struct stat st {};
  if (::stat(target_.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    const std::string kind = kindOfFile(st.st_mode);
    fail((kind == "not a regular file" ? kind : "it is " + kind + ", not a regular file") +
             " (give the path of a file to create or replace)",
         0);
  }
  // A random name beside the target (same file system, so that rename is atomic), created
  // exclusively (O_EXCL: whatever is planted there, a symbolic link above all, is not
  // followed) with the usual permissions (0666 less the umask).  The bytes go through this
  // descriptor; the name is never opened again.
  const fs::path dir = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  std::string base = target_.filename().string();
  if (base.size() > 200) base.resize(200);
  for (int attempt = 0;; ++attempt) {
    temp_ = dir / ("." + base + ".tmp-" + hex(randomBits()));
    buf_.fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (buf_.fd >= 0) break;
    const int error = errno;
    if (error != EEXIST || attempt > 100) {
      temp_.clear();
      fail("cannot create a file in " + dir.string(), error);
    }
  }
  open_ = true;
  slot_ = listTemporary(temp_.string());
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::discard() {
  if (!open_) return;
  open_ = false;
  if (buf_.fd >= 0) ::close(buf_.fd);
  buf_.fd = -1;
  if (!temp_.empty()) ::unlink(temp_.c_str());
  unlistTemporary(slot_);
  slot_ = -1;
}

void AtomicFile::fail(const std::string& what, int error) {
  discard();
  throw WriteError("cannot write " + target_.string() + ": " + what +
                   (error ? std::string(": ") + std::strerror(error) : std::string()));
}

bool AtomicFile::good() {
  if (!out_ && error_ == 0) error_ = buf_.error ? buf_.error : EIO;
  return static_cast<bool>(out_);
}

void AtomicFile::commit() {
  if (!open_) throw WriteError("cannot write " + target_.string() + ": already committed or discarded");
  if (!good()) fail("a write failed", error_);
  if (!buf_.drain()) fail("a write failed", buf_.error ? buf_.error : EIO);
  // Sync before the rename: a crash must not leave an empty file under the target's name.
  if (::fsync(buf_.fd) != 0) fail("syncing it failed", errno);
  const int fd = buf_.fd;
  buf_.fd = -1;
  if (::close(fd) != 0) fail("closing it failed", errno);
  if (::rename(temp_.c_str(), target_.c_str()) != 0) fail("renaming the temporary file failed", errno);
  open_ = false;
  unlistTemporary(slot_);
  slot_ = -1;
  // Sync the directory too, so that the rename itself survives a crash.
  const fs::path dir = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  Fd d{::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)};
  if (d.fd >= 0) ::fsync(d.fd);
}

bool sameFile(const fs::path& a, const fs::path& b) {
  struct stat sa {}, sb {};
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

void refuseOverwritingInputs(const fs::path& output, const std::vector<fs::path>& inputs,
                             const std::string& command) {
  for (const fs::path& in : inputs)
    if (!in.empty() && !output.empty() && sameFile(output, in))
      throw std::invalid_argument((command.empty() ? "" : command + ": ") + "the output " +
                                  output.string() + " is the input " +
                                  in.string() + " (give another output file)");
}

void writeFileAtomically(const fs::path& target, const std::string& content) {
  AtomicFile f(target);
  f.stream() << content;
  f.commit();
}

DirectoryLock::DirectoryLock(const fs::path& dir, const std::string& command) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  const fs::path file = dir / ".walker.lock";
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd_ < 0)
    throw WriteError("cannot lock " + dir.string() + ": cannot open " + file.string() + ": " +
                     std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    char holder[256] = {0};
    const ssize_t n = ::pread(fd_, holder, sizeof holder - 1, 0);
    std::string who = n > 0 ? std::string(holder, static_cast<std::size_t>(n)) : "another run";
    while (!who.empty() && (who.back() == '\n' || who.back() == '\0')) who.pop_back();
    ::close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK)
      throw WriteError(dir.string() + " is in use: " + who +
                       " is writing into it (wait for it, or give another directory)");
    throw WriteError("cannot lock " + dir.string() + ": " + std::strerror(error));
  }
  const std::string me = command + " (pid " + std::to_string(::getpid()) + ")\n";
  if (::ftruncate(fd_, 0) == 0) {
    const ssize_t w = ::pwrite(fd_, me.data(), me.size(), 0);
    (void)w;  // the lock holds whether or not its note could be written
  }
}

DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) ::close(fd_);
}

PrivateDirectory::PrivateDirectory(const fs::path& parent) {
  std::string templ = (parent / ".walker-private-XXXXXX").string();
  if (::mkdtemp(templ.data()) == nullptr)
    throw WriteError("cannot write into " + parent.string() + ": cannot make a directory there: " +
                     std::strerror(errno));
  path_ = templ;
}

PrivateDirectory::~PrivateDirectory() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

void moveIntoPlace(const fs::path& from, const fs::path& target) {
  struct stat st {};
  if (::lstat(target.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode)) {
    const std::string kind = kindOfFile(st.st_mode);
    throw WriteError("cannot write " + target.string() + ": " +
                     (kind == "not a regular file" ? kind : "it is " + kind + ", not a regular file"));
  }
  if (::rename(from.c_str(), target.c_str()) != 0)
    throw WriteError("cannot write " + target.string() + ": renaming " + from.string() +
                     " failed: " + std::strerror(errno));
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  Fd d{::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)};
  if (d.fd >= 0) ::fsync(d.fd);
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
