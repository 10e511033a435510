// Running gnuplot without a shell, and quoting text for its scripts (gnuplot.hpp).
#include <walker/io/gnuplot.hpp>

#include <system_error>

#include <walker/io/files.hpp>
#include <walker/io/process.hpp>

namespace walker::io {

namespace fs = std::filesystem;

std::string gnuplotString(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q += "''";
    else if ((c >= 0 && c < 0x20) || c == 0x7f)
      q += ' ';
    else
      q += c;
  }
  return q + "'";
}

std::string runGnuplot(const std::string& gnuplot, const fs::path& dir, const std::string& name,
                       const fs::path& shown_dir) {
  // gnuplot opens its output by name and follows whatever is there: it writes into a
  // private directory (its data files found through the load path), and the PNG and the
  // log are then renamed into place, like every other output (files.hpp).
  const std::string failed = "gnuplot failed on " + (shown_dir / (name + ".gp")).string() + " (";
  const std::string see = "; see " + (shown_dir / (name + ".log")).string() + ")";
  try {
    const fs::path script = fs::absolute(dir / (name + ".gp"));
    const PrivateDirectory work(dir);
    ProgramOptions po;
    po.working_dir = work.path();
    po.output_file = work.path() / (name + ".log");
    po.timeout_seconds = 300;
    const ProgramResult r = runProgram(
        {gnuplot, "-e", "set loadpath " + gnuplotString(fs::absolute(dir).string()), script.string()},
        po);
    const fs::path png = work.path() / (name + ".png");
    std::error_code ec;
    if (fs::exists(po.output_file, ec)) moveIntoPlace(po.output_file, dir / (name + ".log"));
    if (!r.ok() || !fs::exists(png, ec) || fs::file_size(png, ec) == 0)
      return failed + r.describe() + see;
    moveIntoPlace(png, dir / (name + ".png"));
  } catch (const WriteError& e) {
    return failed + e.what() + ")";
  }
  return "";
}

}  // namespace walker::io
