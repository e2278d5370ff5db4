// Progress lines: rewritten in place on a terminal, one per frame otherwise (logs stay readable).
#include "pipeline/progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <nlohmann/json.hpp>

namespace meniscus::pipeline {

Progress::Progress(int total, ProgressStyle style)
    : total_(total), style_(style), tty_(style == ProgressStyle::text && isatty(2)), start_(std::chrono::steady_clock::now()) {}

double Progress::elapsed_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(int done, int frame, const std::vector<std::pair<std::string, double>>& seconds) {
  if (style_ == ProgressStyle::quiet) return;
  const double el = elapsed_seconds();
  const double eta = done > 0 ? el * (total_ - done) / done : 0.0;
  if (style_ == ProgressStyle::json) {
    nlohmann::ordered_json j = {{"frame", frame}, {"done", done}, {"total", total_}, {"elapsed", el}, {"eta", eta}};
    j["seconds"] = nlohmann::ordered_json::object();
    for (const auto& [stage, s] : seconds) j["seconds"][stage] = s;
    std::fprintf(stderr, "%s\n", j.dump().c_str());
  } else {
    std::fprintf(stderr, "%sframe %d (%d/%d)  elapsed %.1fs  ETA %.1fs%s", tty_ ? "\r" : "", frame, done, total_, el,
                 eta, tty_ ? "   " : "\n");
  }
  std::fflush(stderr);
}

void Progress::message(const std::string& line) const {
  if (style_ == ProgressStyle::quiet) return;
  if (style_ == ProgressStyle::json) {
    std::fprintf(stderr, "%s\n", nlohmann::json({{"message", line}}).dump().c_str());
  } else {
    std::fprintf(stderr, "%s%s\n", tty_ ? "\r" : "", line.c_str());
  }
}

void Progress::finish() {
  if (tty_) std::fprintf(stderr, "\n");
}

}  // namespace meniscus::pipeline
