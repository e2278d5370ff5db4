// Where frames go (DESIGN.md "one frame, as data"): every output is a sink that takes a Frame,
// and the run loop hands each requested frame to every sink in turn. A new output is a new sink.
#pragma once

#include <filesystem>
#include <memory>
#include <vector>

#include "pipeline/frame_stats.hpp"
#include "pipeline/scene_desc.hpp"
#include "pipeline/simulation.hpp"

namespace meniscus::pipeline {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  /// Writes what this sink makes of the frame. A sink may append its own seconds to `stats`;
  /// the sinks after it (the stats log last) see them.
  virtual void write(const Frame& frame, FrameStats& stats) = 0;
};

using FrameSinks = std::vector<std::unique_ptr<FrameSink>>;

/// The sinks that the scene's "output" settings ask for, each with its folder under `out`
/// prepared (InputError if it cannot be written), in the order they write: preview, render,
/// turntable, mesh export, then `extra`, then the stats log, last so that it records the
/// seconds of all the others.
FrameSinks make_sinks(const SceneDesc& scene, const std::filesystem::path& out, FrameSinks extra = {});
/// The image sinks alone (preview, render, turntable), for drawing frames again from the mesh cache.
FrameSinks make_image_sinks(const SceneDesc& scene, const std::filesystem::path& out);

}  // namespace meniscus::pipeline
