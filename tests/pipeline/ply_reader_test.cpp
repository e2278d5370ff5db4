// The PLY reader: both encodings and byte orders, skipped properties, polygons, and the
// malformed files it must refuse in one line without reserving what the header claims.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <string>

#include "pipeline/mesh_io.hpp"
#include "pipeline/ply_reader.hpp"
#include "tracker/mesh_validate.hpp"
#include "tracker/primitive_meshes.hpp"

namespace meniscus::pipeline {
namespace {

std::string error_of(const std::string& bytes) {
  try {
    read_ply(bytes);
  } catch (const PlyError& e) {
    return e.what();
  }
  return "";
}

const char* kTetHeader =
    "ply\nformat ascii 1.0\ncomment a tetrahedron\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
const char* kTetBody = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

TEST(PlyReader, ReadsTheBinaryFilesWeWrite) {
  const auto mesh = tracker::make_icosphere({0.4, 0.5, 0.6}, 0.2, 0.03, tracker::kFirstLiquid)
                        .material_mesh(tracker::kFirstLiquid);
  const std::vector<std::uint8_t> bytes = encode_ply(mesh);
  const PlyMesh back = read_ply({reinterpret_cast<const char*>(bytes.data()), bytes.size()});
  ASSERT_EQ(back.positions.size(), mesh.positions.size());
  ASSERT_EQ(back.triangles.size(), mesh.triangles.size());
  EXPECT_NEAR(tracker::enclosed_volume(back.positions, back.triangles),
              tracker::enclosed_volume(mesh.positions, mesh.triangles), 1e-6);
}

TEST(PlyReader, ReadsAsciiWithOtherPropertiesAndElementsSkipped) {
  const std::string ply =
      "ply\r\nformat ascii 1.0\r\nelement vertex 4\r\nproperty double x\r\nproperty float nx\r\n"
      "property double y\r\nproperty double z\r\nproperty list uchar float extra\r\nelement face 4\r\n"
      "property uchar flags\r\nproperty list uchar uint vertex_indices\r\nelement edge 1\r\nproperty int a\r\n"
      "end_header\r\n"
      "0 9 0 0 2 1 2\n1 9 0 0 0\n0 9 1 0 0\n0 9 0 1 1 5\n"
      "7 3 0 2 1\n7 3 0 1 3\n7 3 0 3 2\n7 3 1 2 3\n"
      "42\n";
  const PlyMesh m = read_ply(ply);
  ASSERT_EQ(m.positions.size(), 4u);
  ASSERT_EQ(m.triangles.size(), 4u);
  EXPECT_NEAR(tracker::enclosed_volume(m.positions, m.triangles), 1.0 / 6.0, 1e-12);
}

TEST(PlyReader, ReadsBigEndianAndFansPolygons) {
  // A unit cube of six quads, big-endian floats and int indices.
  std::string ply =
      "ply\nformat binary_big_endian 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 6\nproperty list uchar int vertex_indices\nend_header\n";
  auto put = [&](auto v) {
    char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    if constexpr (std::endian::native == std::endian::little) std::reverse(b, b + sizeof v);
    ply.append(b, sizeof v);
  };
  for (int i = 0; i < 8; ++i) {
    put(static_cast<float>(i & 1));
    put(static_cast<float>(i >> 1 & 1));
    put(static_cast<float>(i >> 2 & 1));
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    ply.push_back(4);
    for (int v : q) put(static_cast<std::int32_t>(v));
  }
  const PlyMesh m = read_ply(ply);
  ASSERT_EQ(m.triangles.size(), 12u);
  EXPECT_NEAR(tracker::enclosed_volume(m.positions, m.triangles), 1.0, 1e-12);
}

TEST(PlyReader, RefusesMalformedFilesInOneShortLine) {
  const std::string tet = std::string(kTetHeader) + kTetBody;
  EXPECT_EQ(error_of(tet), "");
  const std::pair<std::string, std::string> cases[] = {
      {"ply\nformat ascii 1.0\nelement vertex 4\n", "PLY header without \"end_header\""},
      {"plyx\n", "expected \"ply\" on the first line"},
      {"ply\nend_header\n", "the header has no \"format\" line"},
      {"ply\nformat ascii 2.0\nend_header\n", "line 2: expected \"format"},
      {"ply\nformat ascii 1.0\nproperty float x\nend_header\n", "line 3: a property before any element"},
      {"ply\nformat ascii 1.0\nelement vertex -1\nend_header\n", "line 3: expected \"element <name> <count>\""},
      {"ply\nformat ascii 1.0\nelemen vertex 1\nend_header\n", "line 3: unexpected \"elemen\" in the header"},
      {"ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nend_header\n", "no x, y and z"},
      // A count the file cannot hold is refused before anything is reserved for it.
      {"ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\nproperty float y\n"
       "property float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n0123",
       "element \"vertex\" declares 2000000000 entries"},
      {std::string(kTetHeader) + "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 4\n",
       "face 3 names vertex 4 of 4"},
      {std::string(kTetHeader) + "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n2 0 1\n3 0 3 2\n3 1 2 3\n",
       "face 1 has 2 vertices, expected 3 or more"},
      {std::string(kTetHeader) + "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1.5 3\n3 0 3 2\n3 1 2 3\n",
       "expected a number in a face, found \"1.5\""},
      {std::string(kTetHeader) + "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n", "the file ends inside"},
      {std::string(kTetHeader) + "0 0 zero\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", "expected a number in a vertex, found \"zero\""},
  };
  for (const auto& [bytes, expected] : cases) {
    const std::string e = error_of(bytes);
    EXPECT_NE(e.find(expected), std::string::npos) << "got \"" << e << "\" for\n" << bytes;
    EXPECT_LT(e.size(), 120u) << e;
  }
}

}  // namespace
}  // namespace meniscus::pipeline
