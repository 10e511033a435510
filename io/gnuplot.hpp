// Running gnuplot on a script, and quoting text for its scripts: the one copy that
// `walker plot` (apps/plot.cpp) and the verification report's plots
// (verification/report/report_plots.cpp) share.
//
// gnuplot is run through runProgram (process.hpp): its name and the script's are argv
// entries, never parsed by a shell.  Text that goes into a script (titles, labels, file
// names) goes through gnuplotString, so that it cannot end the string or the command and
// reach gnuplot's own system().
#pragma once

#include <filesystem>
#include <string>

namespace walker::io {

/// A single-quoted gnuplot string.  Inside single quotes gnuplot interprets nothing but
/// '' (a quote); a line break would end the command, so control characters become
/// spaces.
std::string gnuplotString(const std::string& s);

/// Runs the program `gnuplot` on `dir`/<name>.gp in `dir` (its output and errors go to
/// `dir`/<name>.log; it is killed after 300 s).  Returns "" when it succeeded and wrote a
/// non-empty `dir`/<name>.png, else the problem, naming the files as `shown_dir`/... (how
/// the caller's messages name `dir`): "gnuplot failed on SHOWN/<name>.gp (exit status 1;
/// see SHOWN/<name>.log)".  Never throws for gnuplot's failure.
std::string runGnuplot(const std::string& gnuplot, const std::filesystem::path& dir,
                       const std::string& name, const std::filesystem::path& shown_dir);

}  // namespace walker::io
