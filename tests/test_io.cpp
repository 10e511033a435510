// Tests of io/: reading only regular files within a size limit, atomic checked writes,
// and running programs (gnuplot among them) without a shell.
#include <boost/test/unit_test.hpp>

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <csignal>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <walker/io/files.hpp>
#include <walker/io/gnuplot.hpp>
#include <walker/io/process.hpp>

using namespace walker;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() /
                   ("walker_test_io_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The ReadError readRegularFile throws for `path` (fails the test if it reads it).
io::ReadError readError(const std::string& path, std::uintmax_t max = 1000) {
  try {
    io::readRegularFile(path, max);
  } catch (const io::ReadError& e) {
    return e;
  }
  BOOST_FAIL("read " << path);
  throw std::logic_error("unreachable");
}

/// Files in `dir` whose name starts with a dot (the temporary files of AtomicFile).
int hiddenFiles(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string()[0] == '.';
  return n;
}

}  // namespace

BOOST_AUTO_TEST_CASE(reads_regular_files_within_the_limit) {
  const fs::path f = scratch("regular.txt");
  std::ofstream(f) << "hello";
  BOOST_TEST(io::readRegularFile(f.string(), 5) == "hello");
  const io::ReadError e = readError(f.string(), 4);
  BOOST_TEST((e.kind() == io::ReadError::Kind::too_large));
  BOOST_TEST(e.size() == 5u);
  BOOST_TEST(std::string(e.what()) ==
             f.string() + ": it has 5 bytes, more than the limit of 4 bytes");
  fs::remove(f);
}

BOOST_AUTO_TEST_CASE(refuses_what_is_not_a_regular_file) {
  const fs::path fifo = scratch("fifo");
  BOOST_REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const auto t0 = std::chrono::steady_clock::now();
  BOOST_TEST(readError(fifo.string()).why() == "it is a FIFO (named pipe), not a regular file");
  BOOST_TEST(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 5);
  fs::remove(fifo);
  BOOST_TEST(readError("/dev/zero").why() == "it is a character device, not a regular file");
  BOOST_TEST(readError("/").why() == "it is a directory, not a regular file");
  BOOST_TEST(readError("/nonexistent/x").why() == "No such file or directory");
  BOOST_TEST((readError("/dev/zero").kind() == io::ReadError::Kind::unreadable));
}

BOOST_AUTO_TEST_CASE(atomic_file_replaces_the_target_only_on_commit) {
  const fs::path dir = scratch("atomic");
  fs::create_directories(dir);
  const fs::path target = dir / "out.txt";
  std::ofstream(target) << "old";
  {
    io::AtomicFile f(target);
    f.stream() << "new content";
    BOOST_TEST(f.temporary() != target);
    BOOST_TEST(f.temporary().parent_path() == dir);
    BOOST_TEST(slurp(target) == "old");  // nothing touched before commit
    f.commit();
  }
  BOOST_TEST(slurp(target) == "new content");
  BOOST_TEST(hiddenFiles(dir) == 0);
  {
    io::AtomicFile f(target);
    f.stream() << "abandoned";
  }  // destroyed uncommitted: the target keeps its content, no temporary file is left
  BOOST_TEST(slurp(target) == "new content");
  BOOST_TEST(hiddenFiles(dir) == 0);
  io::writeFileAtomically(dir / "fresh.txt", "x");
  BOOST_TEST(slurp(dir / "fresh.txt") == "x");
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(write_errors_name_the_file) {
  // A device is refused, not replaced by the rename (as root it could be) nor written.
  for (const char* device : {"/dev/full", "/dev/null"}) {
    BOOST_CHECK_EXCEPTION(io::writeFileAtomically(device, "x"), io::WriteError,
                          [&](const io::WriteError& e) {
                            return std::string(e.what()) ==
                                   std::string("cannot write ") + device +
                                       ": it is a character device, not a regular file (give "
                                       "the path of a file to create or replace)";
                          });
    struct stat st {};
    BOOST_TEST((::stat(device, &st) == 0 && S_ISCHR(st.st_mode)), device);
  }
  // A FIFO is refused at once (writing it would wait for a reader).
  const fs::path fifo = scratch("fifo");
  BOOST_TEST_REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  BOOST_CHECK_EXCEPTION(io::writeFileAtomically(fifo, "x"), io::WriteError,
                        [](const io::WriteError& e) {
                          return std::string(e.what()).find("it is a FIFO (named pipe)") !=
                                 std::string::npos;
                        });
  fs::remove(fifo);
  // A directory, and a directory where nothing can be created (even by root).
  BOOST_CHECK_EXCEPTION(
      io::AtomicFile{fs::temp_directory_path()}, io::WriteError, [](const io::WriteError& e) {
        return std::string(e.what()).find(": it is a directory") != std::string::npos;
      });
  BOOST_CHECK_EXCEPTION(
      io::AtomicFile{"/proc/walker-test.txt"}, io::WriteError, [](const io::WriteError& e) {
        return std::string(e.what()).rfind(
                   "cannot write /proc/walker-test.txt: cannot create a file in /proc", 0) == 0;
      });
  BOOST_CHECK_THROW(io::AtomicFile{"/nonexistent-dir/x.txt"}, io::WriteError);
}

// A write that fails half-way (a full disk; here a file-size limit, which fails the same
// way with EFBIG) is an error naming the file; the old content stays, no temporary is left.
BOOST_AUTO_TEST_CASE(a_failed_write_keeps_the_old_file) {
  const fs::path dir = scratch("limit");
  fs::create_directories(dir);
  const fs::path target = dir / "out.txt";
  std::ofstream(target) << "old";
  struct rlimit old {};
  ::getrlimit(RLIMIT_FSIZE, &old);
  void (*old_handler)(int) = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = old;
  small.rlim_cur = 4096;
  BOOST_TEST_REQUIRE(::setrlimit(RLIMIT_FSIZE, &small) == 0);
  std::string message;
  try {
    io::writeFileAtomically(target, std::string(1 << 20, 'x'));
  } catch (const io::WriteError& e) {
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  BOOST_TEST(message == "cannot write " + target.string() + ": a write failed: File too large");
  BOOST_TEST(slurp(target) == "old");
  BOOST_TEST(hiddenFiles(dir) == 0);
  fs::remove_all(dir);
}

// Nothing planted beside the target is followed: the temporary name is random and created
// exclusively, so a symbolic link at any name the old scheme used stays untouched.
BOOST_AUTO_TEST_CASE(planted_links_are_not_followed) {
  const fs::path dir = scratch("planted");
  fs::create_directories(dir);
  const fs::path victim = dir / "victim.txt";
  std::ofstream(victim) << "precious";
  for (const char* name : {"out.txt.tmp", ".out.txt.tmp", ".out.txt.tmp0.0"})
    fs::create_symlink(victim, dir / name);
  io::writeFileAtomically(dir / "out.txt", "result");
  BOOST_TEST(slurp(victim) == "precious");
  BOOST_TEST(slurp(dir / "out.txt") == "result");
  BOOST_TEST(!fs::is_symlink(dir / "out.txt"));
  // A symbolic link at the target itself is replaced by the file, not followed.
  fs::create_symlink(victim, dir / "link.txt");
  io::writeFileAtomically(dir / "link.txt", "mine");
  BOOST_TEST(slurp(victim) == "precious");
  BOOST_TEST(!fs::is_symlink(dir / "link.txt"));
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(outputs_that_are_inputs_are_refused) {
  const fs::path dir = scratch("same");
  fs::create_directories(dir);
  std::ofstream(dir / "in.json") << "{}";
  fs::create_hard_link(dir / "in.json", dir / "hard.json");
  fs::create_symlink(dir / "in.json", dir / "soft.json");
  BOOST_TEST(io::sameFile(dir / "in.json", dir / "hard.json"));
  BOOST_TEST(io::sameFile(dir / "in.json", dir / "soft.json"));
  BOOST_TEST(io::sameFile(dir / "in.json", dir / "." / "in.json"));
  BOOST_TEST(!io::sameFile(dir / "in.json", dir / "new.json"));  // missing: not the same
  BOOST_CHECK_EXCEPTION(
      io::refuseOverwritingInputs(dir / "hard.json", {"", dir / "in.json"}, "cmd"),
      std::invalid_argument, [&](const std::invalid_argument& e) {
        return std::string(e.what()) == "cmd: the output " + (dir / "hard.json").string() +
                                            " is the input " + (dir / "in.json").string() +
                                            " (give another output file)";
      });
  io::refuseOverwritingInputs(dir / "new.json", {dir / "in.json"}, "cmd");  // no throw
  fs::remove_all(dir);
}

// Two runs cannot write into one directory: the second is refused at once, naming the
// first; the lock goes with its holder.
BOOST_AUTO_TEST_CASE(a_directory_lock_refuses_a_second_holder) {
  const fs::path dir = scratch("locked");
  {
    const io::DirectoryLock first(dir, "walker verify --suite ci");
    // flock locks belong to the open file description: a second open in this process
    // conflicts like another process would.
    BOOST_CHECK_EXCEPTION(io::DirectoryLock(dir, "walker verify --suite full"), io::WriteError,
                          [&](const io::WriteError& e) {
                            const std::string m = e.what();
                            return m.rfind(dir.string() + " is in use: walker verify --suite ci (pid " +
                                               std::to_string(::getpid()) + ") is writing into it",
                                           0) == 0;
                          });
  }
  const io::DirectoryLock again(dir, "walker verify merge");  // released with its holder
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(a_private_directory_is_removed_with_its_contents) {
  const fs::path parent = scratch("private");
  fs::create_directories(parent);
  fs::path inside;
  {
    const io::PrivateDirectory p(parent);
    inside = p.path();
    BOOST_TEST(fs::is_directory(inside));
    BOOST_TEST(((fs::status(inside).permissions() & fs::perms::group_all) == fs::perms::none));
    std::ofstream(inside / "a.png") << "png";
    io::moveIntoPlace(inside / "a.png", parent / "a.png");
    std::ofstream(inside / "left.log") << "log";
  }
  BOOST_TEST(!fs::exists(inside));
  BOOST_TEST(slurp(parent / "a.png") == "png");
  BOOST_CHECK_THROW(io::moveIntoPlace(parent / "a.png", "/dev/null"), io::WriteError);
  fs::remove_all(parent);
}

BOOST_AUTO_TEST_CASE(writable_directories_are_checked_before_the_work) {
  const fs::path dir = scratch("out") / "a" / "b";
  io::ensureWritableDirectory(dir);
  BOOST_TEST(fs::is_directory(dir));
  BOOST_TEST(fs::is_empty(dir));  // the probe is gone
  const fs::path file = scratch("plain-file");
  std::ofstream(file) << "x";
  BOOST_CHECK_EXCEPTION(
      io::ensureWritableDirectory(file), io::WriteError, [&](const io::WriteError& e) {
        return std::string(e.what()).rfind("cannot write into " + file.string() + ": ", 0) == 0;
      });
  BOOST_CHECK_EXCEPTION(
      io::ensureWritableDirectory("/proc/walker-out"), io::WriteError, [](const io::WriteError& e) {
        return std::string(e.what()).rfind("cannot write into /proc/walker-out: ", 0) == 0;
      });
  BOOST_CHECK_THROW(io::ensureWritableDirectory("/proc"), io::WriteError);
  fs::remove_all(scratch("out"));
  fs::remove(file);
}

BOOST_AUTO_TEST_CASE(programs_run_without_a_shell) {
  const fs::path marker = scratch("marker");
  io::ProgramOptions o;
  o.capture_output = true;
  // Shell syntax in an argument is just text.
  const std::string arg = "$(touch " + marker.string() + "); `touch " + marker.string() + "` | ;";
  const io::ProgramResult r = io::runProgram({"echo", arg}, o);
  BOOST_TEST(r.ok(), r.describe());
  BOOST_TEST(r.output == arg + "\n");
  BOOST_TEST(!fs::exists(marker));

  o.stdin_text = "line one\nline two\n";
  BOOST_TEST(io::runProgram({"cat"}, o).output == *o.stdin_text);
  o.stdin_text.reset();

  const io::ProgramResult exit3 = io::runProgram({"sh", "-c", "exit 3"}, o);
  BOOST_TEST(exit3.started);
  BOOST_TEST(exit3.exit_code == 3);
  BOOST_TEST(!exit3.ok());
  BOOST_TEST(exit3.describe() == "exit status 3");

  const io::ProgramResult missing = io::runProgram({"walker-no-such-program"}, o);
  BOOST_TEST(!missing.started);
  BOOST_TEST(missing.describe() ==
             "cannot start: No such file or directory (walker-no-such-program)");

  o.timeout_seconds = 0.5;
  const auto t0 = std::chrono::steady_clock::now();
  const io::ProgramResult slow = io::runProgram({"sleep", "30"}, o);
  BOOST_TEST(slow.timed_out);
  BOOST_TEST(slow.describe() == "timed out (killed)");
  BOOST_TEST(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 10);
  BOOST_TEST(slow.wall_seconds >= 0.5);

  // Cancelled from another thread: killed at once, not at the timeout.
  std::atomic<bool> cancel{false};
  o.timeout_seconds = 30;
  o.cancel = &cancel;
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    cancel = true;
  });
  const io::ProgramResult stopped = io::runProgram({"sleep", "30"}, o);
  canceller.join();
  BOOST_TEST(stopped.cancelled);
  BOOST_TEST(!stopped.timed_out);
  BOOST_TEST(!stopped.ok());
  BOOST_TEST(stopped.describe() == "cancelled (killed)");
  // The cancel comes 0.2 s after the canceller starts, which is before runProgram starts
  // its clock (on a loaded machine by tens of ms), so only "at once, not at the timeout"
  // is a fact about runProgram.
  BOOST_TEST(stopped.wall_seconds > 0);
  BOOST_TEST(stopped.wall_seconds < 5);
  o.cancel = nullptr;

  // Working directory and an output file.
  const fs::path dir = scratch("cwd");
  fs::create_directories(dir);
  io::ProgramOptions p;
  p.working_dir = dir;
  p.output_file = dir / "log.txt";
  BOOST_TEST(io::runProgram({"pwd"}, p).ok());
  BOOST_TEST(slurp(dir / "log.txt") == fs::canonical(dir).string() + "\n");
  fs::remove_all(dir);

  BOOST_TEST(io::findProgram("sh") != "");
  BOOST_TEST(io::findProgram("walker-no-such-program") == "");
  BOOST_CHECK_THROW(io::runProgram({}), std::invalid_argument);
}

// gnuplot's runner (io/gnuplot.hpp): the script's name is an argument, never shell text; a
// failure names the files as the caller shows them.  Quoted script text cannot end its
// string or its line.
BOOST_AUTO_TEST_CASE(gnuplot_runs_without_a_shell_and_quotes_its_strings) {
  BOOST_TEST(io::gnuplotString("it's") == "'it''s'");
  BOOST_TEST(io::gnuplotString("a\nb\x7f") == "'a b '");
  BOOST_TEST(io::gnuplotString("\xCE\xB5 [rad/s]") == "'\xCE\xB5 [rad/s]'");  // UTF-8 kept

  const fs::path dir = scratch("gnuplot");
  fs::create_directories(dir);
  // The fake writes <script>.png into its working directory, as `set output` does, and
  // says what it ran.
  const fs::path fake = dir / "fake-gnuplot";
  {
    std::ofstream out(fake);
    out << "#!/bin/sh\nfor a; do s=\"$a\"; done\nb=$(basename \"$s\" .gp)\n"
           "echo plotting \"$b.gp\"\nprintf x > \"$b.png\"\n";
  }
  fs::permissions(fake, fs::perms::owner_all);
  const std::string name = "x; touch pwned";
  // Links planted where the PNG and the log go are replaced, never followed.
  std::ofstream(dir / "victim") << "precious";
  fs::create_symlink(dir / "victim", dir / (name + ".png"));
  fs::create_symlink(dir / "victim", dir / (name + ".log"));
  BOOST_TEST(io::runGnuplot(fake.string(), dir, name, "plots") == "");
  BOOST_TEST(fs::file_size(dir / (name + ".png")) == 1u);
  BOOST_TEST(!fs::is_symlink(dir / (name + ".png")));
  BOOST_TEST(slurp(dir / (name + ".log")) == "plotting " + name + ".gp\n");
  BOOST_TEST(slurp(dir / "victim") == "precious");
  BOOST_TEST(!fs::exists(dir / "pwned"));

  BOOST_TEST(io::runGnuplot("false", dir, "fig", "plots") ==
             "gnuplot failed on plots/fig.gp (exit status 1; see plots/fig.log)");
  // Exit status 0 without a PNG is a failure too.
  BOOST_TEST(io::runGnuplot("true", dir, "fig", "plots") ==
             "gnuplot failed on plots/fig.gp (exit status 0; see plots/fig.log)");
  const std::string missing = io::runGnuplot("walker-no-such-gnuplot", dir, "fig", dir);
  BOOST_TEST(missing.rfind("gnuplot failed on " + (dir / "fig.gp").string() + " (cannot start: ",
                           0) == 0,
             missing);
  fs::remove_all(dir);
}
