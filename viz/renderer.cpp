#include "renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace shearer::viz {
namespace {

/// Faces meeting at less than this angle share smoothed normals (involute flanks); sharper
/// edges (tips, caps) stay crisp.
constexpr double kCreaseAngle = 40.0 * M_PI / 180.0;
/// Contact spots a single item can be coloured by (a sun or ring with up to this many planets).
constexpr int kMaxContacts = 12;

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
uniform mat4 u_view_proj;
uniform mat4 u_model;
out vec3 v_pos;
out vec3 v_nrm;
void main() {
  vec4 p = u_model * vec4(a_pos, 1.0);
  v_pos = p.xyz;
  v_nrm = mat3(u_model) * a_nrm;
  gl_Position = u_view_proj * p;
}
)";

const char* kFragmentShader = R"(#version 330 core
in vec3 v_pos;
in vec3 v_nrm;
uniform vec3 u_color;
uniform float u_spec;
uniform vec3 u_to_viewer;
uniform vec3 u_key;
uniform vec3 u_fill;
uniform vec3 u_up;
uniform int u_ncontact;
uniform vec4 u_contact[12];
uniform float u_contact_r[12];
out vec4 frag;
// Load colour: yellow at no load, orange at the operating point, red at twice it.
vec3 heat(float x) {
  vec3 a = vec3(1.0, 0.92, 0.25), b = vec3(1.0, 0.48, 0.05), c = vec3(0.80, 0.05, 0.05);
  return x < 0.5 ? mix(a, b, x * 2.0) : mix(b, c, x * 2.0 - 1.0);
}
void main() {
  vec3 n = normalize(v_nrm);
  if (!gl_FrontFacing) n = -n;
  vec3 base = u_color;
  for (int i = 0; i < u_ncontact; ++i) {
    float d = length(v_pos.xy - u_contact[i].xy);
    float w = 1.0 - smoothstep(0.5 * u_contact_r[i], u_contact_r[i], d);
    float load = u_contact[i].w;
    vec3 hc = load >= 0.0 ? heat(clamp(0.5 * load, 0.0, 1.0)) : vec3(0.15, 0.45, 1.0);
    base = mix(base, hc, w * clamp(1.5 * abs(load), 0.0, 1.0) * 0.9);
  }
  float hemi = 0.5 + 0.5 * dot(n, u_up);
  float amb = 0.22 + 0.12 * hemi;
  float d1 = max(dot(n, u_key), 0.0), d2 = max(dot(n, u_fill), 0.0);
  vec3 h = normalize(u_key + u_to_viewer);
  float s = pow(max(dot(n, h), 0.0), 48.0) * u_spec;
  vec3 c = base * (amb + 0.75 * d1 + 0.28 * d2) + vec3(s);
  frag = vec4(clamp(c, 0.0, 1.0), 1.0);
}
)";

const char* kBackgroundVertex = R"(#version 330 core
out float v_y;
void main() {
  vec2 p = vec2((gl_VertexID == 1) ? 3.0 : -1.0, (gl_VertexID == 2) ? 3.0 : -1.0);
  v_y = 0.5 * (p.y + 1.0);
  gl_Position = vec4(p, 0.0, 1.0);
}
)";

const char* kBackgroundFragment = R"(#version 330 core
in float v_y;
out vec4 frag;
void main() {
  frag = vec4(mix(vec3(0.74, 0.77, 0.81), vec3(0.95, 0.96, 0.97), clamp(v_y, 0.0, 1.0)), 1.0);
}
)";

GLuint compile(GLenum type, const char* src) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("GL shader: ") + log);
  }
  return s;
}

GLuint link(const char* vs, const char* fs) {
  const GLuint p = glCreateProgram();
  const GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("GL program: ") + log);
  }
  return p;
}

/// Triangles of a polygonal mesh with crease-angle normals, as interleaved position/normal
/// floats in the decoration's frame.
std::vector<float> triangles(const SimTK::DecorativeMesh& d) {
  const SimTK::PolygonalMesh& m = d.getMesh();
  const SimTK::Transform& X = d.getTransform();
  const int nv = m.getNumVertices(), nf = m.getNumFaces();
  std::vector<SimTK::Vec3> fn(nf);  // area-weighted face normals
  std::vector<std::vector<int>> faces_of(nv);
  for (int f = 0; f < nf; ++f) {
    SimTK::Vec3 n(0);
    const int k = m.getNumVerticesForFace(f);
    for (int i = 0; i < k; ++i) {
      const SimTK::Vec3& a = m.getVertexPosition(m.getFaceVertex(f, i));
      const SimTK::Vec3& b = m.getVertexPosition(m.getFaceVertex(f, (i + 1) % k));
      n += SimTK::Vec3((a[1] - b[1]) * (a[2] + b[2]), (a[2] - b[2]) * (a[0] + b[0]),
                       (a[0] - b[0]) * (a[1] + b[1]));
    }
    fn[f] = 0.5 * n;
    for (int i = 0; i < k; ++i) faces_of[m.getFaceVertex(f, i)].push_back(f);
  }
  const double cos_crease = std::cos(kCreaseAngle);
  std::vector<float> out;
  for (int f = 0; f < nf; ++f) {
    const double area = fn[f].norm();
    if (!(area > 0)) continue;
    const SimTK::Vec3 nf_unit = fn[f] / area;
    const int k = m.getNumVerticesForFace(f);
    std::vector<SimTK::Vec3> pos(k), nrm(k);
    for (int i = 0; i < k; ++i) {
      const int v = m.getFaceVertex(f, i);
      SimTK::Vec3 n(0);
      for (int g : faces_of[v]) {
        const double ag = fn[g].norm();
        if (ag > 0 && SimTK::dot(fn[g] / ag, nf_unit) > cos_crease) n += fn[g];
      }
      pos[i] = X * m.getVertexPosition(v);
      nrm[i] = X.R() * n.normalize();
    }
    for (int i = 1; i + 1 < k; ++i)
      for (int j : {0, i, i + 1})
        for (const SimTK::Vec3* a : {&pos[j], &nrm[j]})
          for (int c = 0; c < 3; ++c) out.push_back(static_cast<float>((*a)[c]));
  }
  return out;
}

std::array<float, 16> glMatrix(const SimTK::Transform& X) {
  std::array<float, 16> m{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m[c * 4 + r] = static_cast<float>(X.R()[r][c]);
    m[12 + r] = static_cast<float>(X.p()[r]);
  }
  m[15] = 1;
  return m;
}

}  // namespace

struct Renderer::Gl {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> buffer;  // RGBA, bottom row first
  GLuint program = 0, background = 0, empty_vao = 0;
  GLuint fbo = 0, color_rb = 0, depth_rb = 0;
  GLint u_view_proj = -1, u_model = -1, u_color = -1, u_spec = -1, u_to_viewer = -1, u_key = -1,
        u_fill = -1, u_up = -1, u_ncontact = -1, u_contact = -1, u_contact_r = -1;
  struct Mesh {
    GLuint vao = 0, vbo = 0;
    GLsizei count = 0;
    int item = 0;
  };
  std::vector<Mesh> meshes;
  const TrainScene* scene = nullptr;
};

Renderer::Renderer(int width, int height, int samples)
    : w_(width), h_(height), gl_(std::make_unique<Gl>()) {
  if (width < 16 || height < 16 || width > 8192 || height > 8192)
    throw std::invalid_argument("renderer: size must lie in [16, 8192] pixels");
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  gl_->ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!gl_->ctx) throw std::runtime_error("OSMesa: cannot create a GL 3.3 core context");
  gl_->buffer.assign(static_cast<std::size_t>(w_) * h_ * 4, 0);
  makeCurrent();
  gl_->program = link(kVertexShader, kFragmentShader);
  gl_->background = link(kBackgroundVertex, kBackgroundFragment);
  glGenVertexArrays(1, &gl_->empty_vao);
  const GLuint p = gl_->program;
  gl_->u_view_proj = glGetUniformLocation(p, "u_view_proj");
  gl_->u_model = glGetUniformLocation(p, "u_model");
  gl_->u_color = glGetUniformLocation(p, "u_color");
  gl_->u_spec = glGetUniformLocation(p, "u_spec");
  gl_->u_to_viewer = glGetUniformLocation(p, "u_to_viewer");
  gl_->u_key = glGetUniformLocation(p, "u_key");
  gl_->u_fill = glGetUniformLocation(p, "u_fill");
  gl_->u_up = glGetUniformLocation(p, "u_up");
  gl_->u_ncontact = glGetUniformLocation(p, "u_ncontact");
  gl_->u_contact = glGetUniformLocation(p, "u_contact");
  gl_->u_contact_r = glGetUniformLocation(p, "u_contact_r");
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  samples_ = samples > 1 ? std::min(samples, static_cast<int>(max_samples)) : 0;
  if (samples_ > 1) {
    glGenFramebuffers(1, &gl_->fbo);
    glGenRenderbuffers(1, &gl_->color_rb);
    glGenRenderbuffers(1, &gl_->depth_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, gl_->color_rb);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_RGBA8, w_, h_);
    glBindRenderbuffer(GL_RENDERBUFFER, gl_->depth_rb);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_DEPTH_COMPONENT24, w_, h_);
    glBindFramebuffer(GL_FRAMEBUFFER, gl_->fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              gl_->color_rb);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                              gl_->depth_rb);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      samples_ = 0;
    }
  }
  if (glGetError() != GL_NO_ERROR) throw std::runtime_error("GL: error while setting up");
}

Renderer::~Renderer() {
  if (!gl_->ctx) return;
  makeCurrent();
  for (const Gl::Mesh& m : gl_->meshes) {
    glDeleteBuffers(1, &m.vbo);
    glDeleteVertexArrays(1, &m.vao);
  }
  glDeleteVertexArrays(1, &gl_->empty_vao);
  if (gl_->fbo) {
    glDeleteFramebuffers(1, &gl_->fbo);
    glDeleteRenderbuffers(1, &gl_->color_rb);
    glDeleteRenderbuffers(1, &gl_->depth_rb);
  }
  glDeleteProgram(gl_->program);
  glDeleteProgram(gl_->background);
  OSMesaDestroyContext(gl_->ctx);
}

void Renderer::makeCurrent() {
  if (!OSMesaMakeCurrent(gl_->ctx, gl_->buffer.data(), GL_UNSIGNED_BYTE, w_, h_))
    throw std::runtime_error("OSMesa: cannot make the context current");
}

std::string Renderer::rendererInfo() const {
  const_cast<Renderer*>(this)->makeCurrent();
  const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(r ? r : "?") + ", OpenGL " + (v ? v : "?");
}

void Renderer::setScene(const TrainScene& scene, PartSet parts) {
  makeCurrent();
  for (const Gl::Mesh& m : gl_->meshes) {
    glDeleteBuffers(1, &m.vbo);
    glDeleteVertexArrays(1, &m.vao);
  }
  gl_->meshes.clear();
  gl_->scene = &scene;
  for (std::size_t i = 0; i < scene.items().size(); ++i) {
    const SceneItem& it = scene.items()[i];
    if (!parts.has(it.part)) continue;
    const std::vector<float> data = triangles(it.mesh);
    Gl::Mesh m;
    m.item = static_cast<int>(i);
    m.count = static_cast<GLsizei>(data.size() / 6);
    glGenVertexArrays(1, &m.vao);
    glGenBuffers(1, &m.vbo);
    glBindVertexArray(m.vao);
    glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)),
                 data.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                          reinterpret_cast<const void*>(3 * sizeof(float)));
    gl_->meshes.push_back(m);
  }
  glBindVertexArray(0);
}

void Renderer::render(const SceneFrame& frame, Image& out) {
  if (!gl_->scene) throw std::logic_error("renderer: setScene() first");
  if (frame.X_GB.size() != gl_->scene->items().size())
    throw std::invalid_argument("renderer: frame does not belong to the scene");
  makeCurrent();
  glBindFramebuffer(GL_FRAMEBUFFER, samples_ > 1 ? gl_->fbo : 0);
  glViewport(0, 0, w_, h_);
  glDisable(GL_DEPTH_TEST);
  glUseProgram(gl_->background);
  glBindVertexArray(gl_->empty_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glClear(GL_DEPTH_BUFFER_BIT);
  drawItems(frame, camera_);
  if (inset_) {
    glEnable(GL_SCISSOR_TEST);
    glScissor(inset_rect_.x, h_ - inset_rect_.y - inset_rect_.h, inset_rect_.w, inset_rect_.h);
    glClearColor(0.92f, 0.93f, 0.95f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    drawItems(frame, inset_camera_);
    glDisable(GL_SCISSOR_TEST);
  }
  if (samples_ > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, gl_->fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glBlitFramebuffer(0, 0, w_, h_, 0, 0, w_, h_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }
  glFinish();
  if (glGetError() != GL_NO_ERROR) throw std::runtime_error("GL: error while drawing");
  if (out.width() != w_ || out.height() != h_) out.resize(w_, h_);
  for (int y = 0; y < h_; ++y) {
    const unsigned char* src = gl_->buffer.data() + static_cast<std::size_t>(h_ - 1 - y) * w_ * 4;
    std::uint8_t* dst = out.row(y);
    for (int x = 0; x < w_; ++x) {
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
}

void Renderer::setInset(const Camera& camera, const Viewport& rect) {
  inset_ = true;
  inset_camera_ = camera;
  inset_rect_ = rect;
}

void Renderer::drawItems(const SceneFrame& frame, const Camera& camera) {
  const TrainScene& scene = *gl_->scene;
  glUseProgram(gl_->program);
  const auto vp = camera.viewProjection();
  glUniformMatrix4fv(gl_->u_view_proj, 1, GL_FALSE, vp.data());
  const SimTK::Vec3 back = camera.towardsViewer(), right = camera.right(), up = camera.up();
  const SimTK::Vec3 key = (-0.45 * right + 0.65 * up + 0.75 * back).normalize();
  const SimTK::Vec3 fill = (0.7 * right - 0.25 * up + 0.6 * back).normalize();
  glUniform3f(gl_->u_to_viewer, float(back[0]), float(back[1]), float(back[2]));
  glUniform3f(gl_->u_key, float(key[0]), float(key[1]), float(key[2]));
  glUniform3f(gl_->u_fill, float(fill[0]), float(fill[1]), float(fill[2]));
  glUniform3f(gl_->u_up, float(up[0]), float(up[1]), float(up[2]));
  for (const Gl::Mesh& m : gl_->meshes) {
    const SceneItem& it = scene.items()[m.item];
    glUniformMatrix4fv(gl_->u_model, 1, GL_FALSE, glMatrix(frame.X_GB[m.item]).data());
    const SimTK::Vec3 c = it.mesh.getColor();
    glUniform3f(gl_->u_color, float(c[0]), float(c[1]), float(c[2]));
    glUniform1f(gl_->u_spec, static_cast<float>(it.specular));
    float spots[4 * kMaxContacts] = {};
    float radii[kMaxContacts] = {};
    int n = 0;
    for (int ci : it.contacts) {
      if (n == kMaxContacts || ci >= static_cast<int>(frame.contact_p.size())) break;
      for (int k = 0; k < 3; ++k) spots[4 * n + k] = static_cast<float>(frame.contact_p[ci][k]);
      spots[4 * n + 3] = static_cast<float>(frame.contact_load[ci]);
      radii[n] = static_cast<float>(scene.contacts()[ci].radius);
      ++n;
    }
    glUniform1i(gl_->u_ncontact, n);
    glUniform4fv(gl_->u_contact, kMaxContacts, spots);
    glUniform1fv(gl_->u_contact_r, kMaxContacts, radii);
    glBindVertexArray(m.vao);
    glDrawArrays(GL_TRIANGLES, 0, m.count);
  }
  glBindVertexArray(0);
}

std::vector<SweptBound> partBounds(const TrainScene& scene, PartSet parts) {
  std::vector<SweptBound> b;
  for (const SceneItem& it : scene.items())
    if (parts.has(it.part)) b.push_back(it.bound);
  return b;
}

}  // namespace shearer::viz
