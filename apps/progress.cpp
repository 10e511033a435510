#include <walker/apps/progress.hpp>

#include <algorithm>
#include <cmath>

namespace walker::apps {

Progress::Progress(std::string what, double total, std::string unit, bool terminal,
                   std::FILE* out, double interval_seconds)
    : what_(std::move(what)),
      total_(total),
      unit_(std::move(unit)),
      terminal_(terminal),
      out_(out),
      interval_(interval_seconds),
      start_(Clock::now()) {}

std::string Progress::duration(double seconds) {
  char buf[48];
  const long s = std::lround(std::max(0.0, seconds));
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld h %02ld min", s / 3600, (s % 3600) / 60);
  else if (s >= 60)
    std::snprintf(buf, sizeof buf, "%ld min %02ld s", s / 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld s", s);
  return buf;
}

std::string Progress::line(const std::string& what, double done, double total,
                           const std::string& unit, double elapsed) {
  const double fraction = total > 0 ? std::clamp(done / total, 0.0, 1.0) : 0.0;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s: %5.1f %% (%.4g of %.4g%s), %s elapsed", what.c_str(),
                100 * fraction, done, total, unit.c_str(), duration(elapsed).c_str());
  std::string out = buf;
  if (fraction > 0 && fraction < 1)
    out += ", about " + duration(elapsed * (1 - fraction) / fraction) + " left";
  return out;
}

void Progress::update(double done) {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  if (elapsed - last_print_ < (terminal_ ? 0.2 : interval_)) return;
  last_print_ = elapsed;
  const std::string text = line(what_, done, total_, unit_, elapsed);
  if (terminal_)
    std::fprintf(out_, "\r%s\033[K", text.c_str());
  else
    std::fprintf(out_, "%s\n", text.c_str());
  std::fflush(out_);
  printed_ = true;
}

void Progress::finish() {
  if (terminal_ && printed_) {
    std::fprintf(out_, "\r\033[K");
    std::fflush(out_);
  }
  printed_ = false;
}

}  // namespace walker::apps
