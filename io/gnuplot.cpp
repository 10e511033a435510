// Running gnuplot without a shell, and quoting text for its scripts (gnuplot.hpp).
#include <walker/io/gnuplot.hpp>

#include <system_error>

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
  ProgramOptions po;
  po.working_dir = dir;
  po.output_file = dir / (name + ".log");
  po.timeout_seconds = 300;
  const ProgramResult r = runProgram({gnuplot, name + ".gp"}, po);
  const fs::path png = dir / (name + ".png");
  std::error_code ec;
  if (!r.ok() || !fs::exists(png) || fs::file_size(png, ec) == 0)
    return "gnuplot failed on " + (shown_dir / (name + ".gp")).string() + " (" + r.describe() +
           "; see " + (shown_dir / (name + ".log")).string() + ")";
  return "";
}

}  // namespace walker::io
