#include <walker/verification/runner/messages.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace walker::verify {

namespace {

void writeAll(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w <= 0) return;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}

/// The simulated time in "At t = 0.0899924, ..." or NaN.
double messageTime(const std::string& text) {
  const auto at = text.find("At t = ");
  if (at == std::string::npos) return std::numeric_limits<double>::quiet_NaN();
  return std::strtod(text.c_str() + at + 7, nullptr);
}

}  // namespace

StderrCapture::StderrCapture(bool echo, std::function<void(double, const std::string&)> on_message)
    : echo_(echo), on_message_(std::move(on_message)) {
  int fds[2];
  std::fflush(stderr);
  if (::pipe(fds) != 0) return;  // no capture: messages stay on stderr
  saved_ = ::dup(2);
  if (saved_ < 0 || ::dup2(fds[1], 2) < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    if (saved_ >= 0) ::close(saved_);
    saved_ = -1;
    return;
  }
  ::close(fds[1]);
  ::fcntl(saved_, F_SETFD, FD_CLOEXEC);
  ::fcntl(fds[0], F_SETFD, FD_CLOEXEC);
  read_end_ = fds[0];
  active_ = true;
  reader_ = std::thread([this] { readLoop(); });
}

StderrCapture::~StderrCapture() {
  if (!active_) return;
  std::fflush(stderr);
  ::dup2(saved_, 2);  // closes the pipe's last write end: the reader sees end of file
  reader_.join();
  ::close(read_end_);
  ::close(saved_);
}

void StderrCapture::write(const std::string& text) const {
  writeAll(active_ ? saved_ : 2, text.data(), text.size());
}

// A CPodes message is a block: a line starting "[CPODES", then its text lines, ended by a
// blank line.  Other lines pass through unchanged.
void StderrCapture::readLoop() {
  std::string pending, block;
  bool in_block = false;
  char buf[4096];
  auto line = [&](const std::string& l) {
    if (!in_block && l.rfind("[CPODES", 0) == 0) {
      in_block = true;
      block = l + "\n";
    } else if (in_block) {
      block += l + "\n";
      if (l.find_first_not_of(" \t\r") == std::string::npos && block.size() > l.size() + 1) {
        in_block = false;
        on_message_(messageTime(block), block);
      }
    } else if (!l.empty()) {
      const std::string out = l + "\n";
      writeAll(saved_, out.data(), out.size());
      return;
    }
    if (echo_) {
      const std::string out = l + "\n";
      writeAll(saved_, out.data(), out.size());
    }
  };
  for (;;) {
    const ssize_t n = ::read(read_end_, buf, sizeof buf);
    if (n <= 0) break;
    pending.append(buf, static_cast<std::size_t>(n));
    for (std::size_t nl; (nl = pending.find('\n')) != std::string::npos;) {
      line(pending.substr(0, nl));
      pending.erase(0, nl + 1);
    }
  }
  if (!pending.empty()) line(pending);
  if (in_block) on_message_(messageTime(block), block);
}

}  // namespace walker::verify
