// Per-frame statistics as JSON lines, merged with what an earlier run left.
#include "pipeline/frame_stats.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

#include "pipeline/output_files.hpp"

namespace meniscus::pipeline {
namespace {

nlohmann::ordered_json object_of(const std::vector<std::pair<std::string, double>>& fields) {
  nlohmann::ordered_json o = nlohmann::ordered_json::object();
  for (const auto& [key, v] : fields) o[key] = v;
  return o;
}

}  // namespace

std::string FrameStats::to_json_line() const {
  nlohmann::ordered_json j;
  j["frame"] = frame;
  j["time"] = time;
  j["substeps"] = substeps;
  nlohmann::ordered_json mats = nlohmann::ordered_json::object();
  for (const auto& m : materials) {
    mats[m.name] = {{"triangles", m.triangles}, {"volume", m.volume}, {"area", m.area}};
    if (m.particles > 0) mats[m.name]["particles"] = m.particles, mats[m.name]["particle_volume"] = m.particle_volume;
    if (m.rls_area > 0) mats[m.name]["rls_area"] = m.rls_area;
    if (m.volume_change) mats[m.name]["volume_change"] = object_of(m.volume_change->fields());
  }
  j["materials"] = mats;
  j["seconds"] = object_of(seconds);
  if (quality) j["quality"] = object_of(quality->fields());
  if (topology) j["topology"] = object_of(topology->fields());
  if (fluid) j["fluid"] = object_of(fluid->fields());
  if (particles) j["particles"] = object_of(particles->fields());
  if (interconversion) j["interconversion"] = {{"to_rls", interconversion->to_rls}, {"to_mesh", interconversion->to_mesh}};
  return j.dump();
}

StatsLog::StatsLog(std::filesystem::path path, int frame_count) : path_(std::move(path)) {
  std::ifstream in(path_);
  std::string line;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_object() && j.contains("frame") && j["frame"].is_number_integer() && j["frame"].get<int>() < frame_count) {
      lines_[j["frame"].get<int>()] = line;
    }
  }
}

void StatsLog::record(const FrameStats& stats) {
  lines_[stats.frame] = stats.to_json_line();
  std::string text;
  for (const auto& [frame, line] : lines_) text += line + "\n";
  write_file_atomic(path_, text);
}

}  // namespace meniscus::pipeline
