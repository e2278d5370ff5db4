// A strict PLY reader: the header into elements and properties, then the body as ASCII tokens
// or binary scalars, every count checked against the bytes left before anything is reserved.
#include "pipeline/ply_reader.hpp"

#include <bit>
#include <charconv>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>

namespace meniscus::pipeline {
namespace {

enum class Type { i8, u8, i16, u16, i32, u32, f32, f64 };

std::optional<Type> type_named(std::string_view s) {
  if (s == "char" || s == "int8") return Type::i8;
  if (s == "uchar" || s == "uint8") return Type::u8;
  if (s == "short" || s == "int16") return Type::i16;
  if (s == "ushort" || s == "uint16") return Type::u16;
  if (s == "int" || s == "int32") return Type::i32;
  if (s == "uint" || s == "uint32") return Type::u32;
  if (s == "float" || s == "float32") return Type::f32;
  if (s == "double" || s == "float64") return Type::f64;
  return std::nullopt;
}

int size_of(Type t) {
  switch (t) {
    case Type::i8: case Type::u8: return 1;
    case Type::i16: case Type::u16: return 2;
    case Type::i32: case Type::u32: case Type::f32: return 4;
    case Type::f64: return 8;
  }
  return 1;
}

bool integral(Type t) { return t != Type::f32 && t != Type::f64; }

struct Property {
  std::string name;
  Type type = Type::f32;
  bool list = false;
  Type count_type = Type::u8;
};

struct Element {
  std::string name;
  long long count = 0;
  std::vector<Property> properties;
};

enum class Format { none, ascii, little, big };

struct Header {
  Format format = Format::none;
  std::vector<Element> elements;
  size_t body = 0;  // offset of the first byte after "end_header\n"
};

// A token of a header line, cut short for an error message.
std::string quoted(std::string_view s) {
  std::string out(s.substr(0, 24));
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
  }
  return "\"" + out + (s.size() > 24 ? "...\"" : "\"");
}

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

void header_line(Header& h, const std::vector<std::string_view>& w, int line) {
  const std::string at = "line " + std::to_string(line) + ": ";
  if (w[0] == "comment" || w[0] == "obj_info") return;
  if (w[0] == "format") {
    if (w.size() != 3 || w[2] != "1.0") throw PlyError(at + "expected \"format <ascii|binary_little_endian|binary_big_endian> 1.0\"");
    if (w[1] == "ascii") h.format = Format::ascii;
    else if (w[1] == "binary_little_endian") h.format = Format::little;
    else if (w[1] == "binary_big_endian") h.format = Format::big;
    else throw PlyError(at + "unknown format " + quoted(w[1]));
    return;
  }
  if (w[0] == "element") {
    long long n = -1;
    if (w.size() != 3 || std::from_chars(w[2].data(), w[2].data() + w[2].size(), n).ec != std::errc() || n < 0 ||
        n > INT32_MAX) {
      throw PlyError(at + "expected \"element <name> <count>\" with a count from 0 to 2147483647");
    }
    h.elements.push_back({std::string(w[1]), n, {}});
    return;
  }
  if (w[0] == "property") {
    if (h.elements.empty()) throw PlyError(at + "a property before any element");
    Property p;
    if (w.size() == 5 && w[1] == "list") {
      const auto count = type_named(w[2]), item = type_named(w[3]);
      if (!count || !item || !integral(*count)) throw PlyError(at + "expected \"property list <integer type> <type> <name>\"");
      p = {std::string(w[4]), *item, true, *count};
    } else if (w.size() == 3 && type_named(w[1])) {
      p = {std::string(w[2]), *type_named(w[1])};
    } else {
      throw PlyError(at + "expected \"property <type> <name>\" or a list property");
    }
    h.elements.back().properties.push_back(std::move(p));
    return;
  }
  throw PlyError(at + "unexpected " + quoted(w[0]) + " in the header");
}

Header parse_header(std::string_view bytes) {
  Header h;
  size_t pos = 0;
  for (int line = 1;; ++line) {
    const size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) throw PlyError("PLY header without \"end_header\"");
    const std::vector<std::string_view> w = words(bytes.substr(pos, end - pos));
    pos = end + 1;
    if (line == 1) {
      if (w.size() != 1 || w[0] != "ply") throw PlyError("expected \"ply\" on the first line");
      continue;
    }
    if (w.empty()) continue;
    if (w.size() == 1 && w[0] == "end_header") break;
    header_line(h, w, line);
  }
  if (h.format == Format::none) throw PlyError("the header has no \"format\" line");
  h.body = pos;
  return h;
}

// The body as a stream of scalars, ASCII or binary.
class Body {
 public:
  Body(std::string_view bytes, Format format) : bytes_(bytes), format_(format) {}

  size_t left() const { return bytes_.size() - pos_; }
  // The fewest bytes one value of type t can take here (a digit and a separator in ASCII).
  int min_size(Type t) const { return format_ == Format::ascii ? 2 : size_of(t); }

  double next(Type t, const char* what) {
    return format_ == Format::ascii ? next_token(t, what) : next_binary(t, what);
  }

 private:
  double next_token(Type t, const char* what) {
    while (pos_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[pos_]))) ++pos_;
    size_t end = pos_;
    while (end < bytes_.size() && !std::isspace(static_cast<unsigned char>(bytes_[end]))) ++end;
    if (end == pos_) throw PlyError(std::string("the file ends inside ") + what);
    double v = 0;
    const auto r = std::from_chars(bytes_.data() + pos_, bytes_.data() + end, v);
    if (r.ec != std::errc() || r.ptr != bytes_.data() + end || (integral(t) && v != std::floor(v))) {
      throw PlyError(std::string("expected a number in ") + what + ", found " + quoted(bytes_.substr(pos_, end - pos_)));
    }
    pos_ = end;
    return v;
  }
  double next_binary(Type t, const char* what) {
    const int n = size_of(t);
    if (left() < static_cast<size_t>(n)) throw PlyError(std::string("the file ends inside ") + what);
    unsigned char b[8];
    std::memcpy(b, bytes_.data() + pos_, n);
    pos_ += n;
    if ((format_ == Format::big) == (std::endian::native == std::endian::little)) {
      for (int i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    }
    switch (t) {
      case Type::i8: return static_cast<std::int8_t>(b[0]);
      case Type::u8: return b[0];
      case Type::i16: return as<std::int16_t>(b);
      case Type::u16: return as<std::uint16_t>(b);
      case Type::i32: return as<std::int32_t>(b);
      case Type::u32: return as<std::uint32_t>(b);
      case Type::f32: return as<float>(b);
      case Type::f64: return as<double>(b);
    }
    return 0;
  }
  template <class T>
  static double as(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return static_cast<double>(v);
  }

  std::string_view bytes_;
  size_t pos_ = 0;
  Format format_;
};

// Which of an element's properties the mesh needs.
struct Roles {
  int x = -1, y = -1, z = -1, radius = -1, indices = -1;
};

Roles roles_of(const Element& e) {
  Roles r;
  for (int i = 0; i < static_cast<int>(e.properties.size()); ++i) {
    const Property& p = e.properties[i];
    if (e.name == "vertex" && !p.list) {
      if (p.name == "x") r.x = i;
      if (p.name == "y") r.y = i;
      if (p.name == "z") r.z = i;
      if (p.name == "radius") r.radius = i;
    }
    if (e.name == "face" && p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) r.indices = i;
  }
  return r;
}

void check_sizes(const Header& h, const Body& body) {
  for (const Element& e : h.elements) {
    long long min = 0;
    for (const Property& p : e.properties) min += body.min_size(p.list ? p.count_type : p.type);
    if (min > 0 && e.count > static_cast<long long>(body.left()) / min) {
      throw PlyError("element " + quoted(e.name) + " declares " + std::to_string(e.count) +
                     " entries, more than the " + std::to_string(body.left()) + " bytes after the header can hold");
    }
  }
}

void read_face(Body& body, const Property& p, long long face, long long vertices, PlyMesh& out) {
  const double n = body.next(p.count_type, "a face");
  if (n == 0) throw PlyError("face " + std::to_string(face) + " has no vertices");
  if (n < 3) throw PlyError("face " + std::to_string(face) + " has " + std::to_string(static_cast<int>(n)) + " vertices, expected 3 or more");
  if (n * body.min_size(p.type) > static_cast<double>(body.left())) throw PlyError("the file ends inside face " + std::to_string(face));
  std::array<int, 3> t{};
  for (int k = 0; k < static_cast<int>(n); ++k) {
    const double v = body.next(p.type, "a face");
    if (!(v >= 0 && v < static_cast<double>(vertices))) {
      throw PlyError("face " + std::to_string(face) + " names vertex " + std::to_string(static_cast<long long>(v)) +
                     " of " + std::to_string(vertices));
    }
    // Fanned from the first corner; a polygon of a closed mesh is expected to be convex.
    if (k == 0) t[0] = static_cast<int>(v);
    else if (k == 1) t[2] = static_cast<int>(v);
    else {
      t[1] = t[2];
      t[2] = static_cast<int>(v);
      out.triangles.push_back(t);
    }
  }
}

}  // namespace

namespace {

PlyMesh read_body(std::string_view bytes, bool need_faces) {
  const Header h = parse_header(bytes);
  Body body(bytes.substr(h.body), h.format);
  long long vertices = -1;
  bool faces = false;
  for (const Element& e : h.elements) {
    const Roles r = roles_of(e);
    if ((e.name == "vertex" && vertices >= 0) || (e.name == "face" && faces)) {
      throw PlyError("a second element " + quoted(e.name));
    }
    if (e.name == "vertex") {
      if (r.x < 0 || r.y < 0 || r.z < 0) throw PlyError("the vertex element has no x, y and z");
      vertices = e.count;
    }
    if (e.name == "face" && r.indices < 0) throw PlyError("the face element has no \"vertex_indices\" list");
    faces |= e.name == "face";
  }
  if (vertices < 0) throw PlyError("no vertex element");
  if (!faces && need_faces) throw PlyError("no face element");
  check_sizes(h, body);
  PlyMesh out;
  out.positions.reserve(static_cast<size_t>(vertices));
  for (const Element& e : h.elements) {
    const Roles r = roles_of(e);
    for (long long i = 0; i < e.count; ++i) {
      Vec3 p = Vec3::Zero();
      for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
        const Property& prop = e.properties[k];
        if (k == r.indices) {
          read_face(body, prop, i, vertices, out);
          continue;
        }
        if (prop.list) {
          const double n = body.next(prop.count_type, "a list");
          if (n < 0 || n * body.min_size(prop.type) > static_cast<double>(body.left())) throw PlyError("the file ends inside a list");
          for (int j = 0; j < static_cast<int>(n); ++j) body.next(prop.type, "a list");
          continue;
        }
        const double v = body.next(prop.type, e.name == "vertex" ? "a vertex" : "an element");
        if (k == r.x) p.x() = v;
        if (k == r.y) p.y() = v;
        if (k == r.z) p.z() = v;
        if (k == r.radius) out.radius.push_back(v);
      }
      if (e.name == "vertex") out.positions.push_back(p);
    }
  }
  return out;
}

}  // namespace

PlyMesh read_ply(std::string_view bytes) { return read_body(bytes, true); }
PlyMesh read_ply_points(std::string_view bytes) { return read_body(bytes, false); }

}  // namespace meniscus::pipeline
