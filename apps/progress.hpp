// Progress of a long job on stderr: elapsed wall time and an estimate of the time left.
//
// On a terminal it is a single line, rewritten in place (at most every 0.2 s) and cleared
// by finish(); elsewhere (a pipe, a log file) a plain line every `interval` seconds, so
// that a log shows the job is alive without filling up.  The estimate assumes the rest
// goes at the average pace so far.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace walker::apps {

class Progress {
 public:
  /// `what` starts every line (e.g. "simulate"); `total` is the amount of work in the
  /// units of update(), named by `unit` (e.g. " s simulated"), > 0; `terminal`: rewrite
  /// one line.
  Progress(std::string what, double total, std::string unit, bool terminal,
           std::FILE* out = stderr, double interval_seconds = 10.0);
  /// Reports that `done` of the total is done (non-decreasing).
  void update(double done);
  /// Ends the progress line (a terminal's line is cleared).
  void finish();

  /// "1 h 02 min", "3 min 05 s", "12 s": the form the lines use.
  static std::string duration(double seconds);
  /// The line for `done` of `total` after `elapsed` wall seconds.
  static std::string line(const std::string& what, double done, double total,
                          const std::string& unit, double elapsed);

 private:
  using Clock = std::chrono::steady_clock;
  std::string what_;
  double total_;
  std::string unit_;
  bool terminal_;
  std::FILE* out_;
  double interval_;
  Clock::time_point start_;
  double last_print_ = 0;  // the first line after one period: quick jobs print none
  bool printed_ = false;
};

}  // namespace walker::apps
