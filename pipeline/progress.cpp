// Progress lines: rewritten in place on a terminal, one per frame otherwise (logs stay readable).
#include "pipeline/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace meniscus::pipeline {

Progress::Progress(int total, bool quiet)
    : total_(total), quiet_(quiet), tty_(isatty(2)), start_(std::chrono::steady_clock::now()) {}

double Progress::elapsed_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(int done, int frame) {
  if (quiet_) return;
  const double el = elapsed_seconds();
  const double eta = done > 0 ? el * (total_ - done) / done : 0.0;
  std::fprintf(stderr, "%sframe %d (%d/%d)  elapsed %.1fs  ETA %.1fs%s", tty_ ? "\r" : "", frame,
               done, total_, el, eta, tty_ ? "   " : "\n");
  std::fflush(stderr);
}

void Progress::message(const std::string& line) const {
  if (quiet_) return;
  std::fprintf(stderr, "%s%s\n", tty_ ? "\r" : "", line.c_str());
}

void Progress::finish() {
  if (!quiet_ && tty_) std::fprintf(stderr, "\n");
}

}  // namespace meniscus::pipeline
