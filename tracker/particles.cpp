// Particles: spawning from removed pieces, motion, absorption.
#include "tracker/particles.hpp"

#include <algorithm>
#include <cmath>

namespace meniscus::tracker {
namespace {

double density_of(const ParticleOptions& o, MaterialId m) {
  return m >= 0 && static_cast<size_t>(m) < o.density.size() ? o.density[m] : 0.0;
}

// Removes the particles `gone` picks, booking them into `count` and `volume`.
template <class Pred>
void remove_if(std::vector<Particle>& particles, Pred gone, int& count, double& volume) {
  auto keep = std::remove_if(particles.begin(), particles.end(), [&](const Particle& p) {
    if (!gone(p)) return false;
    ++count;
    volume += particle_volume(p);
    return true;
  });
  particles.erase(keep, particles.end());
}

}  // namespace

std::vector<std::pair<std::string, double>> ParticleStats::fields() const {
  return {{"spawned", spawned}, {"absorbed", absorbed}, {"left", left},
          {"spawned_volume", spawned_volume}, {"absorbed_volume", absorbed_volume}, {"left_volume", left_volume},
          {"film_droplets", film_droplets}};
}

void spawn_particles(std::vector<Particle>& particles, const std::vector<RemovedPiece>& pieces,
                     const VelocityField* u, double t, ParticleStats& stats) {
  for (const RemovedPiece& piece : pieces) {
    if (!(piece.volume > 0) || piece.material < kFirstLiquid) continue;
    Particle p;
    p.position = piece.centroid;
    p.velocity = u ? u->at(piece.centroid, t) : Vec3::Zero();
    p.radius = std::cbrt(piece.volume / 4.18879020478639098);
    p.material = piece.material;
    particles.push_back(p);
    ++stats.spawned;
    stats.spawned_volume += piece.volume;
  }
}

void advance_particles(std::vector<Particle>& particles, const VelocityField& u, double t, double dt,
                       const ParticleOptions& o, const MediumAt& medium, ParticleStats& stats) {
  for (Particle& p : particles) {
    if (!o.ballistic) {
      const Vec3 mid = p.position + 0.5 * dt * u.at(p.position, t);
      p.velocity = u.at(mid, t + 0.5 * dt);
      p.position += dt * p.velocity;
      continue;
    }
    // Buoyancy: gravity scaled by the density the particle displaces.
    const double rho = density_of(o, p.material);
    const double around = medium ? density_of(o, medium(p.position)) : 0.0;
    const Vec3 g = rho > 0 ? Vec3(o.gravity * (1.0 - around / rho)) : o.gravity;
    p.velocity = (p.velocity + dt * (g + o.drag * u.at(p.position, t))) / (1.0 + dt * o.drag);
    Vec3 next = p.position + dt * p.velocity;
    if (o.solid_distance && o.solid_normal && o.solid_distance(next) < 0) {
      // Into a wall: the velocity loses its part into it, and the particle slides if it can.
      const Vec3 n = o.solid_normal(p.position);
      p.velocity -= std::min(0.0, p.velocity.dot(n)) * n;
      next = p.position + dt * p.velocity;
      if (o.solid_distance(next) < 0) continue;
    }
    p.position = next;
  }
  if (o.domain.empty()) return;
  remove_if(particles, [&](const Particle& p) {
    return ((p.position - o.domain.min).array() < 0).any() || ((o.domain.max - p.position).array() < 0).any();
  }, stats.left, stats.left_volume);
}

void absorb_particles(std::vector<Particle>& particles, const MediumAt& medium, ParticleStats& stats) {
  remove_if(particles, [&](const Particle& p) { return medium(p.position) == p.material; }, stats.absorbed,
            stats.absorbed_volume);
}

}  // namespace meniscus::tracker
