// Tests of io/: reading only regular files within a size limit, atomic checked writes,
// and running programs (gnuplot among them) without a shell.
#define BOOST_TEST_MODULE io
#include <boost/test/unit_test.hpp>

#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <walker/io/files.hpp>
#include <walker/io/gnuplot.hpp>
#include <walker/io/process.hpp>

using namespace walker;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("walker_test_io_" + name);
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
  // /dev/full: a device is written in place, and the full disk is an error.
  try {
    io::writeFileAtomically("/dev/full", std::string(1 << 16, 'x'));
    BOOST_FAIL("wrote to /dev/full");
  } catch (const io::WriteError& e) {
    BOOST_TEST(std::string(e.what()) ==
               "cannot write /dev/full: a write failed: No space left on device");
  }
  // /dev/null is a device too: written in place, not replaced.
  io::writeFileAtomically("/dev/null", "discarded");
  struct stat st {};
  BOOST_TEST((::stat("/dev/null", &st) == 0 && S_ISCHR(st.st_mode)));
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
  const fs::path fake = dir / "fake-gnuplot";  // writes <script>.png, says what it ran
  {
    std::ofstream out(fake);
    out << "#!/bin/sh\necho plotting \"$1\"\nprintf x > \"${1%.gp}.png\"\n";
  }
  fs::permissions(fake, fs::perms::owner_all);
  const std::string name = "x; touch pwned";
  BOOST_TEST(io::runGnuplot(fake.string(), dir, name, "plots") == "");
  BOOST_TEST(fs::file_size(dir / (name + ".png")) == 1u);
  BOOST_TEST(slurp(dir / (name + ".log")) == "plotting " + name + ".gp\n");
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
