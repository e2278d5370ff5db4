// Stats sink: each frame's statistics line in stats.jsonl (StatsLog), with the seconds of the
// sinks that wrote before it.
#pragma once

#include <filesystem>

#include "pipeline/frame_sink.hpp"
#include "pipeline/frame_stats.hpp"

namespace meniscus::pipeline {

class StatsSink final : public FrameSink {
 public:
  /// Keeps the lines of an existing log at `path` for frames below `frame_count` (StatsLog).
  StatsSink(const std::filesystem::path& path, int frame_count);
  void write(const Frame& frame, FrameStats& stats) override;

 private:
  StatsLog log_;
};

}  // namespace meniscus::pipeline
