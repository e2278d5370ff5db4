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

/// Moves every contact vertex along its contact normal n (the area-weighted normal of its mesh's
/// contact triangles) by distance / 2: outward (into the neighbour) for distance > 0, inward for
/// distance < 0. Opposite copies move apart by |distance|. A vertex contoured from the RLS moves
/// along the lattice edge it lies on instead (paper §8), by (distance / 2) / |n . edge|, so that
/// it stays on its edge; it stays within the middle half of the edge's room either side, and a
/// mesh vertex moves at most a quarter of its shortest edge, so that no triangle folds over.
OffsetStats offset_contacts(std::vector<ExportMesh>& meshes, double distance);

/// Per mesh, per vertex: the solid (index into `solids`) whose surface lies within `reach` of
/// the vertex (or that holds it), or -1. A liquid surface that close to a wall is taken as
/// touching it: the tracker resolves nothing finer.
std::vector<std::vector<int>> solid_neighbours(const std::vector<ExportMesh>& meshes,
                                               const std::vector<ExportMesh>& solids, double reach);

/// The vertices touching a solid (solid_neighbours) moved onto its surface and `distance` beyond
/// it, into the wall (distance > 0: "overlap") or short of it (distance < 0: "gap"), along the
/// wall's normal; a move is halved (up to four times, then dropped) where it would turn an
/// incident triangle over.
OffsetStats offset_against_solids(std::vector<ExportMesh>& meshes, const std::vector<ExportMesh>& solids,
                                  double distance, double reach);

/// Pairs of crossing triangles of m (a self-intersection) that share no vertex, one of them with
/// a `moved` vertex; `cell` bins the triangles (about the edge length).
long count_crossings(const ExportMesh& m, const std::vector<bool>& moved, double cell);

/// Puts back, where a move made a mesh cross itself, the moved vertices of the crossing edge and
/// triangle, until no move adds a crossing; `before` holds the unmoved meshes. Returns how many
/// vertices went back. The offsets' last step, so that none makes a self-intersection.
int undo_crossings(std::vector<ExportMesh>& meshes, const std::vector<ExportMesh>& before, double cell);

struct OffsetReport {
  OffsetStats contacts, walls;
  int undone = 0;  ///< vertices put back by undo_crossings
};
/// "overlap" (distance > 0) or "gap" (distance < 0) as the exports apply it: offset_contacts,
/// then offset_against_solids (walls within `reach`), then undo_crossings.
OffsetReport apply_offsets(std::vector<ExportMesh>& meshes, const std::vector<ExportMesh>& solids, double distance,
                           double reach, double cell);

struct InterfaceMesh {
  int inside = 0;    ///< scene material the normals point out of
  int outside = -1;  ///< scene material they point into (a liquid or a solid); -1: the air
  ExportMesh mesh;   ///< named "<inside>__<outside>" ("air" for -1)
};

/// Each surface between two media once: every liquid's surface against the air, every contact
/// between meshes i < j, oriented out of i into j, and every liquid's surface against a solid
/// (triangles whose three vertices touch that solid, within `reach`). Open meshes, compactly
/// indexed, with the normals and velocities of the vertices they use.
std::vector<InterfaceMesh> interface_meshes(const std::vector<ExportMesh>& meshes, const std::string& air_name,
                                            const std::vector<ExportMesh>& solids = {}, double reach = 0.0);

}  // namespace meniscus::pipeline
