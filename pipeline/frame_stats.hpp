// stats.jsonl: one JSON object per frame (frame, time, per-material triangles and volume,
// seconds per stage, and what the topology, quality and fluid stages did, each as its own
// struct's fields()). Lines of frames that this run does not write are kept as they were.
#pragma once

#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/frame_advance.hpp"
#include "tracker/mesh_quality.hpp"
#include "tracker/mesh_to_rls.hpp"
#include "tracker/particles.hpp"
#include "tracker/topology_pass.hpp"
#include "tracker/volume_ledger.hpp"

namespace meniscus::pipeline {

struct MaterialStats {
  std::string name;
  int triangles = 0;
  double volume = 0.0;
  double area = 0.0;  ///< area of the material's closed mesh
  int particles = 0;  ///< §7 particles of the material, and their volume (not in `volume`)
  double particle_volume = 0.0;
  /// The mesh volume's change over the step that led here, by stage (not for frame 0).
  std::optional<tracker::StageVolumes> volume_change;
  double rls_area = 0.0;  ///< of `area`, what was contoured from RLS regions (S+)
};

struct FrameStats {
  int frame = 0;
  double time = 0.0;
  int substeps = 0;
  std::vector<MaterialStats> materials;
  std::vector<std::pair<std::string, double>> seconds;  ///< stage name -> seconds, in stage order
  std::optional<FluidFrameStats> fluid;              ///< the fluid solver over the frame's substeps
  std::optional<tracker::MeshQualityStats> quality;  ///< the mesh quality pass that led to this frame
  std::optional<tracker::TopologyStats> topology;    ///< the topology pass that led to this frame
  std::optional<tracker::ParticleStats> particles;   ///< particles made, absorbed and gone, when there are any
  std::optional<tracker::ConversionStats> interconversion;  ///< mesh/RLS conversions, when the scene has them on

  std::string to_json_line() const;
};

class StatsLog {
 public:
  /// Reads an existing stats.jsonl at `path`, if any, so its other frames survive; lines of
  /// frames at or beyond `frame_count` (left by a longer earlier version of the scene) go.
  explicit StatsLog(std::filesystem::path path, int frame_count = std::numeric_limits<int>::max());
  /// Replaces the line of this frame and rewrites the file atomically, sorted by frame.
  void record(const FrameStats& stats);

 private:
  std::filesystem::path path_;
  std::map<int, std::string> lines_;
};

}  // namespace meniscus::pipeline
