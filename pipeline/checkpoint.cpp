// Checkpoint files. Layout, version 7 (little-endian, as the machine writes it):
//   "MNSCCKPT", u32 version, u64 header bytes,
//   header: u64 simulation hash, i32 frame, u64 key count, per key: string pointer, string value,
//   u64 state bytes, the state (Simulation::save_state), u64 FNV-1a of the state.
// A string is u64 length + bytes. The header comes first and alone, so that finding the
// checkpoint to resume from reads only headers.
#include "pipeline/checkpoint.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string_view>

#include "base/binary_stream.hpp"
#include "pipeline/input_error.hpp"
#include "pipeline/output_files.hpp"
#include "pipeline/simulation_keys.hpp"

namespace meniscus::pipeline {
namespace fs = std::filesystem;
namespace {

constexpr std::array<char, 8> kMagic{'M', 'N', 'S', 'C', 'C', 'K', 'P', 'T'};
constexpr std::uint32_t kVersion = 7;  // 2: per-stage volumes carry "conversion", regions their wrapping;
                                        // 3: films of wrapped regions; refined SRG nodes numbered by cell blocks;
                                        // 4: per-stage volumes carry "rupture"; 5: and "restoration";
                                        // 6: the volumes restoration aims at (restore_drift);
                                        // 7: attached regions and their S+
constexpr std::uint64_t kMaxHeader = 64ull << 20;
constexpr std::string_view kPrefix = "checkpoint_", kExtension = ".bin";

std::vector<std::uint8_t> encode(const SceneDesc& scene, const Simulation& simulation) {
  BinaryWriter header;
  header.put(simulation_hash(scene.simulation_keys));
  header.put(simulation.frame_index());
  header.put<std::uint64_t>(scene.simulation_keys.size());
  for (const auto& [k, v] : scene.simulation_keys) {
    header.put_string(k);
    header.put_string(v);
  }
  BinaryWriter state;
  simulation.save_state(state);
  BinaryWriter file;
  file.put(kMagic);
  file.put(kVersion);
  file.put<std::uint64_t>(header.bytes().size());
  auto& bytes = file.bytes();
  bytes.insert(bytes.end(), header.bytes().begin(), header.bytes().end());
  file.put<std::uint64_t>(state.bytes().size());
  bytes.insert(bytes.end(), state.bytes().begin(), state.bytes().end());
  file.put(fnv1a(state.bytes()));
  return std::move(file.bytes());
}

// The frame a checkpoint's file name gives, or -1 for any other name.
int frame_of_name(const std::string& name) {
  if (name.size() != kPrefix.size() + 4 + kExtension.size() || name.compare(0, kPrefix.size(), kPrefix) != 0 ||
      name.compare(name.size() - kExtension.size(), kExtension.size(), kExtension) != 0) {
    return -1;
  }
  int frame = 0;
  for (size_t i = kPrefix.size(); i < kPrefix.size() + 4; ++i) {
    if (name[i] < '0' || name[i] > '9') return -1;
    frame = frame * 10 + (name[i] - '0');
  }
  return frame;
}

std::optional<CheckpointFile> read_header(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<std::uint8_t, 20> lead{};
  if (!in.read(reinterpret_cast<char*>(lead.data()), lead.size())) return std::nullopt;
  BinaryReader r(lead);
  if (r.get<std::array<char, 8>>() != kMagic || r.get<std::uint32_t>() != kVersion) return std::nullopt;
  const auto size = r.get<std::uint64_t>();
  if (size > kMaxHeader) return std::nullopt;
  std::vector<std::uint8_t> header(size);
  if (!in.read(reinterpret_cast<char*>(header.data()), std::streamsize(size))) return std::nullopt;
  try {
    BinaryReader h(header);
    CheckpointFile f;
    f.path = path;
    f.hash = h.get<std::uint64_t>();
    f.frame = h.get<int>();
    const auto n = h.get<std::uint64_t>();
    for (std::uint64_t i = 0; i < n; ++i) {
      std::string k = h.get_string();
      f.keys[std::move(k)] = h.get_string();
    }
    return f;
  } catch (const std::runtime_error&) {
    return std::nullopt;
  }
}

}  // namespace

fs::path checkpoint_folder(const fs::path& output_dir) { return output_dir / "checkpoint"; }

std::vector<CheckpointFile> list_checkpoints(const fs::path& output_dir) {
  std::vector<CheckpointFile> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(checkpoint_folder(output_dir), ec)) {
    const int frame = frame_of_name(e.path().filename().string());
    if (frame < 0) continue;
    if (auto f = read_header(e.path()); f && f->frame == frame) out.push_back(std::move(*f));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.frame < b.frame; });
  return out;
}

fs::path write_checkpoint(const fs::path& output_dir, const SceneDesc& scene, const Simulation& simulation) {
  const fs::path folder = prepare_output_folder(checkpoint_folder(output_dir));
  const fs::path path = folder / frame_file_name(std::string(kPrefix), simulation.frame_index(), std::string(kExtension));
  write_file_atomic(path, encode(scene, simulation));
  // Prune: other keys' checkpoints describe frames this run rewrites; of ours, the newest two stay.
  const std::uint64_t hash = simulation_hash(scene.simulation_keys);
  std::vector<CheckpointFile> ours;
  for (CheckpointFile& f : list_checkpoints(output_dir)) {
    if (f.hash != hash) {
      fs::remove(f.path);
    } else {
      ours.push_back(std::move(f));
    }
  }
  if (!scene.output.checkpoint_keep_all) {
    for (size_t i = 0; i + 2 < ours.size(); ++i) fs::remove(ours[i].path);
  }
  return path;
}

std::optional<CheckpointFile> newest_checkpoint(const std::vector<CheckpointFile>& all, const SceneDesc& scene,
                                                int at_most) {
  const std::uint64_t hash = simulation_hash(scene.simulation_keys);
  for (auto it = all.rbegin(); it != all.rend(); ++it) {
    if (it->frame <= at_most && it->hash == hash && it->keys == scene.simulation_keys) return *it;
  }
  return std::nullopt;
}

std::string mismatch_message(const std::vector<CheckpointFile>& all, const SceneDesc& scene) {
  if (all.empty()) return {};
  const CheckpointFile& newest = all.back();
  const std::vector<std::string> keys = differing_keys(newest.keys, scene.simulation_keys);
  std::string list;
  for (size_t i = 0; i < keys.size() && i < 8; ++i) list += (i ? ", " : "") + keys[i];
  if (keys.size() > 8) list += ", and " + std::to_string(keys.size() - 8) + " more";
  return newest.path.string() + ": written by a simulation with other keys (" + list +
         "); expected the scene that wrote it, or a run without --resume to start again";
}

void load_checkpoint(const CheckpointFile& file, Simulation& simulation) {
  std::ifstream in(file.path, std::ios::binary);
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), {}};
  try {
    BinaryReader r(bytes);
    if (r.get<std::array<char, 8>>() != kMagic || r.get<std::uint32_t>() != kVersion) {
      throw std::runtime_error("not a version " + std::to_string(kVersion) + " checkpoint");
    }
    const auto header = r.get<std::uint64_t>();
    if (header > r.left()) throw std::runtime_error("truncated");
    const size_t state_at = bytes.size() - r.left() + header + sizeof(std::uint64_t);
    BinaryReader rest(std::span<const std::uint8_t>(bytes).subspan(bytes.size() - r.left() + header));
    const auto size = rest.get<std::uint64_t>();
    if (size + sizeof(std::uint64_t) != rest.left()) throw std::runtime_error("truncated or padded");
    const std::span<const std::uint8_t> state(bytes.data() + state_at, size);
    BinaryReader tail(std::span<const std::uint8_t>(bytes).subspan(state_at + size));
    if (tail.get<std::uint64_t>() != fnv1a(state)) throw std::runtime_error("checksum does not match");
    BinaryReader s(state);
    simulation.load_state(s);
  } catch (const std::exception& e) {  // a damaged file's bytes may also break an invariant check
    throw InputError(file.path.string() + ": cannot resume from this checkpoint: " + e.what() +
                     "; expected a checkpoint meniscus wrote (delete it to use an earlier one)");
  }
}

}  // namespace meniscus::pipeline
