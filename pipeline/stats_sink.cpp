// stats.jsonl as a sink: the log is rewritten after every frame, so an interrupted run keeps
// the lines of the frames it finished.
#include "pipeline/stats_sink.hpp"

namespace meniscus::pipeline {

StatsSink::StatsSink(const std::filesystem::path& path, int frame_count) : log_(path, frame_count) {}

void StatsSink::write(const Frame&, FrameStats& stats) { log_.record(stats); }

}  // namespace meniscus::pipeline
