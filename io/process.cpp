#include <walker/io/process.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace walker::io {

namespace {

/// A temporary file in TMPDIR (or /tmp), removed on destruction.
struct TempFile {
  std::string path;
  explicit TempFile(const std::string& content) {
    const char* dir = std::getenv("TMPDIR");
    std::string pattern = std::string(dir && *dir ? dir : "/tmp") + "/walker-io-XXXXXX";
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    const int fd = ::mkstemp(name.data());
    if (fd < 0) throw std::runtime_error("cannot create a temporary file in " + pattern + ": " +
                                         std::strerror(errno));
    path = name.data();
    std::size_t done = 0;
    while (done < content.size()) {
      const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const int error = errno;
        ::close(fd);
        ::unlink(path.c_str());
        throw std::runtime_error("cannot write the temporary file " + path + ": " +
                                 std::strerror(error));
      }
      done += static_cast<std::size_t>(n);
    }
    ::close(fd);
  }
  ~TempFile() { ::unlink(path.c_str()); }
};

bool isExecutableFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

}  // namespace

std::string ProgramResult::describe() const {
  if (!started) return "cannot start: " + error;
  if (timed_out) return "timed out (killed)";
  if (cancelled) return "cancelled (killed)";
  if (signal) return "killed by signal " + std::to_string(signal);
  return "exit status " + std::to_string(exit_code);
}

std::string findProgram(const std::string& name) {
  if (name.empty()) return "";
  if (name.find('/') != std::string::npos) return isExecutableFile(name) ? name : "";
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/local/bin:/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    if (isExecutableFile(candidate)) return candidate;
  }
  return "";
}

ProgramResult runProgram(const std::vector<std::string>& argv, const ProgramOptions& options) {
  if (argv.empty() || argv[0].empty()) throw std::invalid_argument("runProgram: no program given");
  ProgramResult r;
  std::optional<TempFile> input, captured;
  try {
    if (options.stdin_text) input.emplace(*options.stdin_text);
    if (options.output_file.empty() && options.capture_output) captured.emplace("");
  } catch (const std::exception& e) {
    r.error = e.what();
    return r;
  }

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string in_path = input ? input->path : "/dev/null";
  const std::string out_path = !options.output_file.empty() ? options.output_file.string()
                               : captured                    ? captured->path
                                                             : "/dev/null";
  // Files first (relative to the caller's directory), then the directory change.
  posix_spawn_file_actions_addopen(&actions, 0, in_path.c_str(), O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  const std::string dir = options.working_dir.string();
  if (!dir.empty()) posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());

  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    r.error = std::string(std::strerror(rc)) + " (" + argv[0] + ")";
    return r;
  }
  r.started = true;

  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  int status = 0;
  const bool poll = options.timeout_seconds > 0 || options.cancel;
  for (;;) {
    const pid_t w = ::waitpid(pid, &status, poll ? WNOHANG : 0);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) {
      r.error = std::string("waitpid: ") + std::strerror(errno);
      r.started = false;
      return r;
    }
    if (w == 0) {
      const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
      const bool late = options.timeout_seconds > 0 && elapsed > options.timeout_seconds;
      const bool cancelled = options.cancel && options.cancel->load();
      if (late || cancelled) {
        ::kill(pid, SIGKILL);
        while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
        r.timed_out = late;
        r.cancelled = !late;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  r.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  if (captured) {
    std::ifstream f(captured->path, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    r.output = s.str();
  }
  return r;
}

}  // namespace walker::io
