// The integrators' own messages.  Simbody's CPodes prints its warnings ("[CPODES ERROR]
// ... mxstep steps taken before reaching tout") straight to the process's standard error,
// from whatever thread is integrating.  While a suite runs, StderrCapture takes file
// descriptor 2 over with a pipe, so that those messages are counted for the whole run (the
// pipe cannot tell which trial's thread printed one: a trial's own count comes from its
// integrator's statistics), not shown raw; anything else on standard error is passed
// through.  With `echo` every line is passed through as well (`walker verify --verbose`).
#pragma once

#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace walker::verify {

class StderrCapture {
 public:
  /// `on_message(time, text)` is called, on the reader thread, once per integrator
  /// message block, with the simulated time the message names (NaN if none).
  StderrCapture(bool echo, std::function<void(double, const std::string&)> on_message);
  ~StderrCapture();  ///< restores standard error
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;
  bool active() const { return active_; }
  /// Writes to the real standard error (progress lines), bypassing the capture.
  void write(const std::string& text) const;

 private:
  void readLoop();
  bool echo_;
  std::function<void(double, const std::string&)> on_message_;
  int saved_ = -1, read_end_ = -1;
  bool active_ = false;
  std::thread reader_;
};

}  // namespace walker::verify
