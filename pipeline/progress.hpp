// Progress on stderr: frame k/N, elapsed time and an ETA; silent with -q. With --progress json,
// one JSON object per line instead (frame, done, total, elapsed, eta, each stage's seconds), for
// wrappers and farm logs.
#pragma once

#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace meniscus::pipeline {

enum class ProgressStyle { text, json, quiet };

class Progress {
 public:
  Progress(int total, ProgressStyle style);
  Progress(int total, bool quiet) : Progress(total, quiet ? ProgressStyle::quiet : ProgressStyle::text) {}
  /// Reports that `done` of `total` frames are finished; `seconds` are the frame's stages.
  void update(int done, int frame, const std::vector<std::pair<std::string, double>>& seconds = {});
  /// A line of its own (json: {"message": line}).
  void message(const std::string& line) const;
  void finish();
  double elapsed_seconds() const;

 private:
  int total_;
  ProgressStyle style_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace meniscus::pipeline
