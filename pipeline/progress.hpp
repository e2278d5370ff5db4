// Progress on stderr: frame k/N, elapsed time and an ETA; silent with -q.
#pragma once

#include <chrono>
#include <string>

namespace meniscus::pipeline {

class Progress {
 public:
  Progress(int total, bool quiet);
  /// Reports that `done` of `total` frames are finished.
  void update(int done, int frame);
  void message(const std::string& line) const;
  void finish();
  double elapsed_seconds() const;

 private:
  int total_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace meniscus::pipeline
