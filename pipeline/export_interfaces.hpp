// How the exports treat the contacts between liquids (paper §8: the two copies of a contact
// are coincident and opposite, which renderers without nested-dielectric priorities draw as
// noise). "overlap" pushes each copy into its neighbour, "gap" pulls it back, so that the copies
// lie `distance` apart along the contact's normal; "interfaces" writes each surface between two
// media once, as an open mesh oriented from one to the other.
#pragma once

#include <string>
#include <vector>

#include "pipeline/export_mesh.hpp"

namespace meniscus::pipeline {

/// Per mesh, per triangle: the index of the mesh whose copy of the same triangle (the same
/// three positions, exactly) it is, or -1 where it faces no other mesh.
std::vector<std::vector<int>> contact_neighbours(const std::vector<ExportMesh>& meshes);

struct OffsetStats {
  int contact_vertices = 0;
  int limited_vertices = 0;  ///< moved less than asked: a quarter of their shortest edge
};

/// Moves every contact vertex along its contact normal (the area-weighted normal of its mesh's
/// contact triangles) by distance / 2: outward (into the neighbour) for distance > 0, inward for
/// distance < 0. Opposite copies move apart by |distance|. No vertex moves more than a quarter of
/// its shortest edge, so no triangle folds over.
OffsetStats offset_contacts(std::vector<ExportMesh>& meshes, double distance);

struct InterfaceMesh {
  int inside = 0;    ///< scene material the normals point out of
  int outside = -1;  ///< scene material they point into; -1: the air
  ExportMesh mesh;   ///< named "<inside>__<outside>" ("air" for -1)
};

/// Each surface between two media once: every liquid's surface against the air, and every
/// contact between meshes i < j, oriented out of i into j. Open meshes, compactly indexed,
/// with the normals and velocities of the vertices they use.
std::vector<InterfaceMesh> interface_meshes(const std::vector<ExportMesh>& meshes, const std::string& air_name);

}  // namespace meniscus::pipeline
