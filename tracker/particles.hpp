// Particles of paper §7: pieces of liquid below the resolution that the tracker would otherwise
// delete (debris removal) become spheres of the same volume, moved by the flow, or in fluid
// scenes by gravity, buoyancy and drag towards the flow (Kim et al. 2007's model, which the
// paper cites as [20]), and absorbed again when they enter their own liquid.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "base/vec.hpp"
#include "tracker/mesh_quality.hpp"
#include "tracker/surface_mesh.hpp"
#include "tracker/velocity_field.hpp"

namespace meniscus::tracker {

struct Particle {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  double radius = 0.0;
  MaterialId material = kAir;
};

inline double particle_volume(const Particle& p) { return 4.18879020478639098 * p.radius * p.radius * p.radius; }

struct ParticleOptions {
  bool enabled = true;     ///< debris becomes particles (off: it is deleted)
  /// Closed pieces of S below this volume, in h^3, become particles too (§7: "e.g. (2.5h)^3").
  double max_volume = 15.625;
  /// Gravity, buoyancy and drag (fluid scenes); off, particles move with the velocity field,
  /// as S does (kinematic scenes).
  bool ballistic = false;
  /// Particles that enter their own liquid rejoin it (removed). Fluid scenes: the volume
  /// control then gives their volume back to the mesh. Off (kinematic scenes), they stay
  /// particles, so that no liquid is lost.
  bool absorb = false;
  Vec3 gravity{0, -9.81, 0};
  double drag = 4.0;            ///< 1/s: the rate at which a particle's velocity relaxes to the flow's
  std::vector<double> density;  ///< per material id (kAir: air), for buoyancy; empty: no buoyancy
  Aabb domain;                  ///< particles that leave it are removed (empty: none are)
  /// The containers: signed distance (negative inside a wall) and outward normal. A particle
  /// does not enter a wall: it stays where it was and keeps only the velocity along the wall.
  std::function<double(const Vec3&)> solid_distance;
  std::function<Vec3(const Vec3&)> solid_normal;
};

/// What happened to particles over a frame.
struct ParticleStats {
  int spawned = 0, absorbed = 0, left = 0;
  double spawned_volume = 0, absorbed_volume = 0, left_volume = 0;
  int film_droplets = 0;  ///< of the spawned, droplets of ruptured films (§6.2, §7)
  std::vector<std::pair<std::string, double>> fields() const;
  bool any() const { return spawned || absorbed || left; }
};

/// What material surrounds a point (air where nothing is known).
using MediumAt = std::function<MaterialId(const Vec3&)>;

/// One particle per removed piece of positive volume: a sphere of its volume at its centroid,
/// with the velocity of u there (zero without u). Pieces turned inside out hold no liquid.
void spawn_particles(std::vector<Particle>& particles, const std::vector<RemovedPiece>& pieces,
                     const VelocityField* u, double t, ParticleStats& stats);

/// Moves the particles from t to t + dt. Ballistic: dv/dt = g (1 - rho_medium / rho_p) +
/// drag (u - v), semi-implicit in the drag; else the midpoint rule through u. Particles that
/// leave the domain are removed.
void advance_particles(std::vector<Particle>& particles, const VelocityField& u, double t, double dt,
                       const ParticleOptions& options, const MediumAt& medium, ParticleStats& stats);

/// Removes the particles whose medium is their own liquid: they have rejoined it.
void absorb_particles(std::vector<Particle>& particles, const MediumAt& medium, ParticleStats& stats);

}  // namespace meniscus::tracker
