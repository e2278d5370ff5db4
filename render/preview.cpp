// OSMesa preview renderer: GL 3.3 core through llvmpipe, one draw call per mesh. Opaque meshes
// go into a multisampled framebuffer, which is resolved; transparent ones then go through
// weighted blended OIT against the resolved depth and are composited (rows come back bottom-up).
#define GL_GLEXT_PROTOTYPES 1
#include "render/preview.hpp"

#include "base/check.hpp"

#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <vector>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "render/camera.hpp"

namespace meniscus::render {
namespace {

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 view_projection;
out vec3 world_position;
out vec3 world_normal;
void main() {
  world_position = position;
  world_normal = normal;
  gl_Position = view_projection * vec4(position, 1.0);
}
)";

// Shading shared by the opaque and the transparent pass.
const char* kShading = R"(#version 330 core
in vec3 world_position;
in vec3 world_normal;
uniform vec3 base_color;
uniform vec3 light_direction;
uniform vec3 eye;
uniform float opacity;
uniform int wire;
vec3 shade() {
  if (wire == 1) return vec3(0.05);
  vec3 n = normalize(world_normal);
  vec3 v = normalize(eye - world_position);
  if (!gl_FrontFacing) n = -n;  // inner shells (bubbles, pockets) face inward
  vec3 l = normalize(light_direction);
  float diffuse = max(dot(n, l), 0.0);
  float fill = 0.5 + 0.5 * n.y;
  vec3 h = normalize(l + v);
  float spec = pow(max(dot(n, h), 0.0), 64.0);
  float rim = pow(1.0 - max(dot(n, v), 0.0), 3.0);
  vec3 c = base_color * (0.25 + 0.65 * diffuse + 0.2 * fill) + vec3(0.35 * spec) + 0.25 * rim;
  return pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2));
}
)";

const char* kOpaqueMain = R"(
out vec4 frag_color;
void main() { frag_color = vec4(shade(), 1.0); }
)";

// Weighted blended order-independent transparency (McGuire & Bavoil 2013): no sorting.
const char* kTransparentMain = R"(
layout(location = 0) out vec4 accum;
layout(location = 1) out float reveal;
void main() {
  vec3 c = shade();
  float a = wire == 1 ? 1.0 : opacity;
  float w = clamp(pow(min(1.0, a * 10.0) + 0.01, 3.0) * 1e8 * pow(1.0 - gl_FragCoord.z * 0.9, 3.0), 1e-2, 3e3);
  accum = vec4(c * a, a) * w;
  reveal = a;
}
)";

const char* kCompositeVertex = R"(#version 330 core
void main() {
  vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";

const char* kCompositeFragment = R"(#version 330 core
uniform sampler2D accum_tex;
uniform sampler2D reveal_tex;
out vec4 frag_color;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec4 a = texelFetch(accum_tex, p, 0);
  float r = texelFetch(reveal_tex, p, 0).r;
  if (r >= 1.0) discard;
  frag_color = vec4(a.rgb / max(a.a, 1e-5), 1.0 - r);
}
)";

GLuint compile(GLenum type, std::initializer_list<const char*> parts) {
  GLuint s = glCreateShader(type);
  const std::vector<const char*> src(parts);
  glShaderSource(s, static_cast<GLsizei>(src.size()), src.data(), nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("preview shader failed to compile: ") + log);
  }
  return s;
}

GLuint link(GLuint vs, GLuint fs) {
  GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) throw std::runtime_error("preview shader program failed to link");
  glDeleteShader(vs);
  glDeleteShader(fs);
  return p;
}

std::vector<Vec3f> vertex_normals(const RenderMesh& m) {
  std::vector<Vec3f> n(m.positions.size(), Vec3f::Zero());
  for (const auto& t : m.triangles) {
    const Vec3f fn = (m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]);
    for (auto v : t) n[v] += fn;  // area-weighted
  }
  for (auto& v : n) {
    const float len = v.norm();
    v = len > 0 ? Vec3f(v / len) : Vec3f(0, 1, 0);
  }
  return n;
}

// Near and far planes from the scene's bounding sphere, so depth precision follows the scene.
std::pair<float, float> depth_range(const RenderScene& scene, const Camera& camera) {
  Vec3f lo = Vec3f::Constant(1e30f), hi = Vec3f::Constant(-1e30f);
  for (const auto& m : scene.meshes) {
    for (const auto& p : m.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  if (lo.x() > hi.x()) return {0.01f, 100.0f};
  const float radius = 0.5f * (hi - lo).norm() + 1e-4f;
  const float dist = (0.5f * (lo + hi) - camera.position).norm();
  const float far_plane = dist + radius;
  return {std::max(far_plane * 1e-4f, dist - radius), far_plane};
}

// Uploads one mesh with its vertex normals and draws it with `program` (bound), filled and,
// with `wireframe`, its edges on top.
void draw_mesh(GLuint program, GLuint vbo, GLuint ibo, const RenderMesh& m, const RenderMaterial& mat, bool wireframe) {
  const auto normals = vertex_normals(m);
  std::vector<float> data;
  data.reserve(m.positions.size() * 6);
  for (size_t i = 0; i < m.positions.size(); ++i) {
    data.insert(data.end(), m.positions[i].data(), m.positions[i].data() + 3);
    data.insert(data.end(), normals[i].data(), normals[i].data() + 3);
  }
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, data.size() * sizeof(float), data.data(), GL_STREAM_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, m.triangles.size() * 3 * sizeof(std::uint32_t), m.triangles.data(),
               GL_STREAM_DRAW);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  glEnableVertexAttribArray(0);
  glEnableVertexAttribArray(1);
  glUniform3f(glGetUniformLocation(program, "base_color"), mat.color.x(), mat.color.y(), mat.color.z());
  glUniform1f(glGetUniformLocation(program, "opacity"), mat.opacity);
  glUniform1i(glGetUniformLocation(program, "wire"), 0);
  const GLsizei count = static_cast<GLsizei>(m.triangles.size() * 3);
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT, nullptr);
  if (wireframe) {
    glUniform1i(glGetUniformLocation(program, "wire"), 1);
    glEnable(GL_POLYGON_OFFSET_LINE);
    glPolygonOffset(-1.0f, -1.0f);
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT, nullptr);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  }
}

// The bound read framebuffer as an image, top row first (GL is bottom-up).
Image read_image(int w, int h) {
  std::vector<unsigned char> rgba(static_cast<size_t>(w) * h * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  glFinish();
  if (GLenum err = glGetError(); err != GL_NO_ERROR) {
    throw std::runtime_error("preview: GL error " + std::to_string(err));
  }
  Image img(w, h);
  for (int y = 0; y < h; ++y) {
    const unsigned char* src = &rgba[static_cast<size_t>(h - 1 - y) * w * 4];
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) img.rgb[(static_cast<size_t>(y) * w + x) * 3 + c] = src[x * 4 + c];
    }
  }
  return img;
}

}  // namespace

struct Preview::Gl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;
  GLuint program = 0, oit_program = 0, composite_program = 0, vao = 0, vbo = 0, ibo = 0;
  GLuint ms_fbo = 0, ms_color = 0, ms_depth = 0, fbo = 0, color = 0, depth = 0;
  GLuint oit_fbo = 0, accum = 0, reveal = 0;
};

Preview::Preview(const PreviewOptions& options) : options_(options), gl_(std::make_unique<Gl>()) {
  MENISCUS_CHECK(options.width > 0 && options.height > 0, "preview size must be positive");
  setenv("GALLIUM_DRIVER", "llvmpipe", 0);  // reproducible images unless the user insists
  // GL 4.5 core (llvmpipe has it); the shaders need only 3.3, which is the fallback.
  for (const auto& [major, minor] : {std::pair{4, 5}, std::pair{3, 3}}) {
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                           OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, major, OSMESA_CONTEXT_MINOR_VERSION, minor, 0};
    gl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
    if (gl_->context) break;
  }
  if (!gl_->context) throw std::runtime_error("OSMesa could not create a GL 4.5 or 3.3 core context");
  gl_->buffer.resize(static_cast<size_t>(options.width) * options.height * 4);
  if (!OSMesaMakeCurrent(gl_->context, gl_->buffer.data(), GL_UNSIGNED_BYTE, options.width,
                         options.height)) {
    throw std::runtime_error("OSMesaMakeCurrent failed");
  }
  gl_->program = link(compile(GL_VERTEX_SHADER, {kVertexShader}), compile(GL_FRAGMENT_SHADER, {kShading, kOpaqueMain}));
  gl_->oit_program =
      link(compile(GL_VERTEX_SHADER, {kVertexShader}), compile(GL_FRAGMENT_SHADER, {kShading, kTransparentMain}));
  gl_->composite_program =
      link(compile(GL_VERTEX_SHADER, {kCompositeVertex}), compile(GL_FRAGMENT_SHADER, {kCompositeFragment}));
  glGenVertexArrays(1, &gl_->vao);
  glGenBuffers(1, &gl_->vbo);
  glGenBuffers(1, &gl_->ibo);

  const int w = options.width, h = options.height, samples = std::max(1, options.samples);
  glGenFramebuffers(1, &gl_->ms_fbo);
  glGenRenderbuffers(1, &gl_->ms_color);
  glGenRenderbuffers(1, &gl_->ms_depth);
  glBindFramebuffer(GL_FRAMEBUFFER, gl_->ms_fbo);
  glBindRenderbuffer(GL_RENDERBUFFER, gl_->ms_color);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, gl_->ms_color);
  glBindRenderbuffer(GL_RENDERBUFFER, gl_->ms_depth);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, gl_->ms_depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("preview: multisampled framebuffer incomplete");
  }
  glGenFramebuffers(1, &gl_->fbo);
  glGenRenderbuffers(1, &gl_->color);
  glGenRenderbuffers(1, &gl_->depth);
  glBindFramebuffer(GL_FRAMEBUFFER, gl_->fbo);
  glBindRenderbuffer(GL_RENDERBUFFER, gl_->color);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, gl_->color);
  glBindRenderbuffer(GL_RENDERBUFFER, gl_->depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, gl_->depth);
  // Transparency targets, single-sampled, sharing the resolved depth.
  auto texture = [&](GLuint& tex, GLenum internal, GLenum format) {
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexImage2D(GL_TEXTURE_2D, 0, internal, w, h, 0, format, GL_FLOAT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  };
  texture(gl_->accum, GL_RGBA16F, GL_RGBA);
  texture(gl_->reveal, GL_R16F, GL_RED);
  glGenFramebuffers(1, &gl_->oit_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, gl_->oit_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, gl_->accum, 0);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, gl_->reveal, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, gl_->depth);
  const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(2, buffers);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("preview: transparency framebuffer incomplete");
  }
}

Preview::~Preview() {
  if (gl_ && gl_->context) OSMesaDestroyContext(gl_->context);
}

Image Preview::render(const RenderScene& scene) { return render(scene, scene.camera); }

Image Preview::render(const RenderScene& scene, const Camera& camera) {
  const int w = options_.width, h = options_.height;
  if (!OSMesaMakeCurrent(gl_->context, gl_->buffer.data(), GL_UNSIGNED_BYTE, w, h)) {
    throw std::runtime_error("OSMesaMakeCurrent failed");
  }
  const auto [near_plane, far_plane] = depth_range(scene, camera);
  const Mat4f vp = projection_matrix(camera, float(w) / float(h), near_plane, far_plane) * view_matrix(camera);
  const Vec3f l = scene.environment.light_direction.normalized();
  auto set_common = [&](GLuint program) {
    glUseProgram(program);
    glUniformMatrix4fv(glGetUniformLocation(program, "view_projection"), 1, GL_FALSE, vp.data());
    glUniform3f(glGetUniformLocation(program, "light_direction"), l.x(), l.y(), l.z());
    glUniform3f(glGetUniformLocation(program, "eye"), camera.position.x(), camera.position.y(), camera.position.z());
  };
  auto draw = [&](GLuint program, const RenderMesh& m) {
    draw_mesh(program, gl_->vbo, gl_->ibo, m, scene.materials.at(m.material), options_.wireframe);
  };
  auto transparent = [&](const RenderMesh& m) { return scene.materials.at(m.material).opacity < 1.0f; };

  // Opaque surfaces, multisampled.
  glBindFramebuffer(GL_FRAMEBUFFER, gl_->ms_fbo);
  glViewport(0, 0, w, h);
  const Vec3f& bg = scene.environment.background;
  glClearColor(bg.x(), bg.y(), bg.z(), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glBindVertexArray(gl_->vao);
  set_common(gl_->program);
  bool any_transparent = false;
  // Touching liquids keep coincident copies of their contact surface: without an order they
  // z-fight. The higher-priority medium (the one the path tracer sees there) is drawn in front.
  std::vector<int> priorities;
  for (const RenderMaterial& mat : scene.materials) priorities.push_back(mat.priority);
  std::sort(priorities.begin(), priorities.end());
  priorities.erase(std::unique(priorities.begin(), priorities.end()), priorities.end());
  glEnable(GL_POLYGON_OFFSET_FILL);
  for (const RenderMesh& m : scene.meshes) {
    if (m.triangles.empty()) continue;
    if (transparent(m)) {
      any_transparent = true;
      continue;
    }
    const int rank = static_cast<int>(std::lower_bound(priorities.begin(), priorities.end(),
                                                       scene.materials.at(m.material).priority) - priorities.begin());
    glPolygonOffset(0.0f, -2.0f * rank);
    draw(gl_->program, m);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, gl_->ms_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, gl_->fbo);
  glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_DEPTH_BUFFER_BIT, GL_NEAREST);

  if (any_transparent) {
    // Transparent surfaces into the accumulation targets, tested against the opaque depth.
    glBindFramebuffer(GL_FRAMEBUFFER, gl_->oit_fbo);
    const float zero[4] = {0, 0, 0, 0}, one[4] = {1, 1, 1, 1};
    glClearBufferfv(GL_COLOR, 0, zero);
    glClearBufferfv(GL_COLOR, 1, one);
    glDepthMask(GL_FALSE);
    glEnable(GL_BLEND);
    glBlendFunci(0, GL_ONE, GL_ONE);
    glBlendFunci(1, GL_ZERO, GL_ONE_MINUS_SRC_COLOR);
    set_common(gl_->oit_program);
    // Behind any coincident opaque surface (the transparent liquid's copy of its contact with
    // an opaque one is hidden by it).
    glPolygonOffset(1.0f, 4.0f);
    for (const RenderMesh& m : scene.meshes) {
      if (!m.triangles.empty() && transparent(m)) draw(gl_->oit_program, m);
    }
    // Composite over the opaque image.
    glBindFramebuffer(GL_FRAMEBUFFER, gl_->fbo);
    glDisable(GL_DEPTH_TEST);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glUseProgram(gl_->composite_program);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, gl_->accum);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, gl_->reveal);
    glUniform1i(glGetUniformLocation(gl_->composite_program, "accum_tex"), 0);
    glUniform1i(glGetUniformLocation(gl_->composite_program, "reveal_tex"), 1);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDepthMask(GL_TRUE);
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, gl_->fbo);
  return read_image(w, h);
}

}  // namespace meniscus::render
