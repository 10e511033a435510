// Running an external program without a shell: the program and its arguments are an
// argv vector handed to posix_spawnp, so nothing in them (a file name, a label read from
// a file) is ever parsed by a shell.
#pragma once

#include <atomic>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace walker::io {

struct ProgramOptions {
  /// Text for the program's standard input (through a temporary file); none: /dev/null.
  std::optional<std::string> stdin_text;
  /// Working directory of the program; empty: the caller's.
  std::filesystem::path working_dir;
  /// The program's standard output and error go to this file (created or truncated; a
  /// relative path is relative to the caller's directory, not working_dir).  Empty: they
  /// are captured into ProgramResult::output when capture_output, else discarded.
  std::filesystem::path output_file;
  bool capture_output = false;
  /// > 0: the program is killed (SIGKILL) once it has run this long [s].
  double timeout_seconds = 0;
  /// Set (from another thread or a signal handler): the program is killed (SIGKILL) within
  /// about 5 ms.
  const std::atomic<bool>* cancel = nullptr;
};

struct ProgramResult {
  bool started = false;    ///< false: it could not be started (`error` says why)
  bool timed_out = false;  ///< killed at the timeout
  bool cancelled = false;  ///< killed because ProgramOptions::cancel was set
  double wall_seconds = 0; ///< how long it ran
  int exit_code = -1;      ///< its exit status, when it exited
  int signal = 0;          ///< the signal that ended it, if one did
  std::string error;       ///< why it could not be started
  std::string output;      ///< standard output and error, when captured
  /// Started, exited by itself with status 0.
  bool ok() const { return started && !timed_out && signal == 0 && exit_code == 0; }
  /// "exit status 0", "exit status 3", "killed by signal 11", "timed out (killed)",
  /// "cancelled (killed)",
  /// "cannot start: No such file or directory (gnuplot)".
  std::string describe() const;
};

/// Runs argv[0] (looked up on PATH unless it contains a slash) with the arguments
/// argv[1..] and waits for it.  Never throws for the program's failure: see the result.
/// Throws std::invalid_argument for an empty argv.
ProgramResult runProgram(const std::vector<std::string>& argv, const ProgramOptions& options = {});

/// The executable file `name` would run as: itself if it contains a slash, else the first
/// match on PATH; empty when there is none.
std::string findProgram(const std::string& name);

}  // namespace walker::io
