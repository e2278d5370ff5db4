// A validated scene file as plain structs (scene file v1, documented in scenes/SCHEMA.md).
// Every field has been checked by parse_scene; builders can trust it.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "render/path_tracer.hpp"
#include "render/preview.hpp"
#include "render/render_scene.hpp"
#include "tracker/fluid/analytic_fields.hpp"
#include "tracker/fluid/fluid_solver.hpp"
#include "tracker/surface_mesh.hpp"
#include "tracker/surface_tracker.hpp"

namespace meniscus::pipeline {

using tracker::MaterialId;

enum class MaterialKind { liquid, air, solid };

/// Density when a material does not give one, kg/m^3 (air at 20 C, water, glass).
constexpr double default_density(MaterialKind k) {
  return k == MaterialKind::air ? 1.2 : k == MaterialKind::solid ? 2500.0 : 1000.0;
}

struct MaterialDesc {
  std::string name;
  MaterialKind kind = MaterialKind::liquid;
  double density = 1000.0;  ///< kg/m^3
  Vec3 color{0.3, 0.5, 0.9};
  double ior = 1.33;
  double opacity = 1.0;  ///< preview only
  MaterialId id = tracker::kAir;  ///< tracker id: 0 solid, 1 air, 2.. liquids in file order
  // Path tracer.
  render::SurfaceKind surface = render::SurfaceKind::dielectric;
  Vec3 albedo{0.8, 0.8, 0.8};
  Vec3 attenuation_color{1, 1, 1};
  double attenuation_distance = 0;  ///< 0: no absorption
  int priority = 0;
};

enum class BodyShape { sphere, box, layer, mesh, slotted_sphere, cylinder, glass, double_bulb, dumbbell, hemisphere };
enum class Representation { mesh, rls };

struct BodyDesc {
  std::string pointer;  ///< where it came from, e.g. "/bodies/2", for later messages
  BodyShape shape = BodyShape::sphere;
  int material = 0;  ///< index into SceneDesc::materials
  Representation representation = Representation::mesh;
  Vec3 center = Vec3::Zero();  ///< sphere, slotted_sphere
  double radius = 0.0;         ///< sphere, slotted_sphere
  double slot_width = 0.0;     ///< slotted_sphere: slot across x, centred on the centre
  double slot_depth = 0.0;     ///< slotted_sphere: from the bottom (lowest y) upwards
  double wall = 0.0, base = 0.0;  ///< glass: wall and bottom thickness; double_bulb: wall
  double neck = 0.0;  ///< double_bulb: radius of the passage between the bulbs' cavities; dumbbell: of its neck
  Vec3 min = Vec3::Zero(), max = Vec3::Zero();  ///< box
  /// layer: fill of the domain below this y; cylinder, glass: extent up from `center`;
  /// double_bulb: distance between the two bulbs' centres, `center` midway between them
  double height = 0.0;
  std::filesystem::path file;                   ///< mesh, resolved against the scene's folder
  double scale = 1.0;                           ///< mesh
  Vec3 translate = Vec3::Zero();                ///< mesh
  double edge_length = 0.0;  ///< target triangle edge; 0 means the grid spacing h
  /// Seconds; > 0: a liquid body that joins at the first frame at or after this time, frame 1
  /// at the earliest (Fig. 12's semispheres, dropped once the oil balls have risen).
  double start = 0.0;
  int start_frame(double fps) const { return std::max(1, static_cast<int>(std::ceil(start * fps - 1e-9))); }
  /// box, layer: vertices at y = perturb_height move up by
  /// amplitude * cos(2 pi x' / wavelength) * cos(2 pi z' / wavelength), x', z' from the domain's minimum
  /// (a single-mode interface perturbation, e.g. for Rayleigh-Taylor).
  double perturb_height = 0.0, perturb_amplitude = 0.0, perturb_wavelength = 0.0;
};

enum class VelocityType { rotation, enright, curl_noise, zones, fluid };

struct VelocityDesc {
  VelocityType type = VelocityType::curl_noise;
  Vec3 center{0.5, 0.5, 0.5};  ///< rotation
  Vec3 axis{0.0, 1.0, 0.0};    ///< rotation
  double period = 1.0;         ///< rotation: one turn; enright: T
  fluid::CurlNoiseOptions curl_noise;
  std::vector<fluid::FlowZone> zones;  ///< zones
  // "fluid": the multi-phase solver; densities come from the materials.
  int fluid_resolution = 0;  ///< cells along the domain's longest axis; 0: half the scene's resolution
  bool open_top = true;      ///< the domain's +y side is open to the air (else a wall)
  /// Volume control's time constant in s (fluid/volume_control.hpp); 0 off.
  double volume_control = 0.015;
  fluid::FluidOptions fluid;
};

struct TimeDesc {
  double fps = 24.0;
  int frames = 48;
  int substeps = 1;   ///< fixed substeps per frame (when cfl == 0)
  double cfl = 0.0;   ///< > 0: substeps so that no vertex moves more than cfl * h per substep
};

struct TrackerDesc {
  tracker::TrackerOptions options;
  tracker::RlsBandOptions rls_band;
  /// rls: every liquid and air body is an RLS region (the pure-RLS method the paper compares
  /// with, Fig. 12 top); solids stay meshes.
  Representation representation = Representation::mesh;
};

enum class UpAxis { y, z };
/// How mesh exports write the two coincident copies of a contact between liquids
/// (pipeline/export_interfaces.hpp).
enum class InterfaceMode { coincident, overlap, gap, interfaces };

/// What the mesh exports write ("output": {"export": {...}}), besides the PLYs' on/off switch.
struct ExportDesc {
  bool glb = false;       ///< mesh/frame_NNNN.glb: every liquid as a named node, glTF materials
  bool vdb = false;       ///< mesh/frame_NNNN.vdb: a narrow-band SDF per liquid, the velocity
  bool solids = true;     ///< the solid bodies once per run, mesh/<solid>.ply (.glb, .vdb)
  bool normals = true;    ///< per-vertex normals in PLY and glTF
  bool velocity = true;   ///< per-vertex velocity (scene units per second) in PLY and glTF
  UpAxis up_axis = UpAxis::y;  ///< PLY and VDB; glTF is y-up by definition
  InterfaceMode interface = InterfaceMode::coincident;
  double offset = 0.03;        ///< overlap, gap: distance between a contact's two copies, in h
  double vdb_voxel = 1.0;      ///< VDB voxel size, in h
  double vdb_half_width = 3.0; ///< VDB narrow band's half width, in voxels
};

struct OutputDesc {
  bool preview = true;
  bool meshes = true;
  ExportDesc exports;
  render::PreviewOptions preview_options;
  bool render = false;  ///< path-traced frames in render/
  bool render_hdr = false;  ///< also the linear radiance as render/frame_0000.hdr
  bool render_progressive = false;  ///< rewrite the frame's PNG after each pass of 1, 2, 4, ... spp
  render::PathTracerOptions render_options;
  /// Turntable of one frame's surfaces in turntable/: the camera orbits its look_at point.
  int turntable_frames = 0;  ///< 0: none
  int turntable_frame = 0;   ///< which simulation frame
  bool turntable_path_traced = false;  ///< path tracer instead of the preview
  /// Checkpoints in checkpoint/ (pipeline/checkpoint): every this many frames and at the end of
  /// every run (0: only at the end); the last two are kept unless checkpoint_keep_all.
  int checkpoint_every = 10;
  bool checkpoint_keep_all = false;
};

struct SceneDesc {
  std::string name;
  std::filesystem::path source;  ///< the scene file
  Aabb domain;
  int resolution = 64;  ///< effective resolution of the finest grid level, longest axis
  std::vector<MaterialDesc> materials;
  std::vector<BodyDesc> bodies;
  VelocityDesc velocity;
  TimeDesc time;
  TrackerDesc tracker;
  render::Camera camera;
  render::Environment environment;
  OutputDesc output;
  /// The keys that decide the simulation (pipeline/simulation_keys): a checkpoint holds them,
  /// and only a scene with the same ones resumes from it.
  std::map<std::string, std::string> simulation_keys;

  /// Grid spacing h of the finest level.
  double h() const { return domain.size().maxCoeff() / resolution; }
  /// Fluid grid cells along the domain's longest axis: velocity.fluid_resolution, or by
  /// default half the scene's resolution (at least 8).
  int fluid_resolution() const {
    return velocity.fluid_resolution > 0 ? velocity.fluid_resolution : std::max(8, resolution / 2);
  }
  const MaterialDesc* find_material(const std::string& name) const;
};

}  // namespace meniscus::pipeline
