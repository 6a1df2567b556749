#include "renderer.h"

#include "forces/constants.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>

namespace shearer::viz {
namespace {

/// Faces meeting at less than this angle share smoothed normals (involute flanks); sharper
/// edges (tips, caps) stay crisp.
constexpr double kCreaseAngle = 40.0 * kPi / 180.0;
/// Contact spots a single item can be coloured by (a sun or ring with up to this many planets).
constexpr int kMaxContacts = 12;

// Lighting per vertex (directional lights and an orthographic camera: exact on flat faces,
// smooth enough on the flanks), so that the fragment work stays small on llvmpipe; only the
// load colour around the pitch points is per fragment.
const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
uniform mat4 u_view_proj;
uniform mat4 u_model;
uniform float u_spec;
uniform vec3 u_to_viewer;
uniform vec3 u_key;
uniform vec3 u_fill;
uniform vec3 u_up;
out vec2 v_xy;
out float v_diffuse;
out float v_specular;
void main() {
  vec4 p = u_model * vec4(a_pos, 1.0);
  vec3 n = normalize(mat3(u_model) * a_nrm);
  // Two-sided: light the side that faces the viewer.
  if (dot(n, u_to_viewer) < 0.0) n = -n;
  float hemi = 0.5 + 0.5 * dot(n, u_up);
  v_diffuse = 0.22 + 0.12 * hemi + 0.75 * max(dot(n, u_key), 0.0) + 0.28 * max(dot(n, u_fill), 0.0);
  v_specular = pow(max(dot(n, normalize(u_key + u_to_viewer)), 0.0), 48.0) * u_spec;
  v_xy = p.xy;
  gl_Position = u_view_proj * p;
}
)";

/// Fragment shader for items coloured by `contacts` pitch points. The count is a compile-time
/// constant: llvmpipe runs a loop over a uniform count slowly even when it is empty.
std::string fragmentShader(int contacts) {
  return "#version 330 core\n#define N_CONTACT " + std::to_string(contacts) + "\n" + R"(
in vec2 v_xy;
in float v_diffuse;
in float v_specular;
uniform vec3 u_color;
out vec4 frag;
#if N_CONTACT > 0
uniform vec4 u_contact[N_CONTACT];
uniform float u_contact_r[N_CONTACT];
// Load colour: yellow at no load, orange at the operating point, red at twice it.
vec3 heat(float x) {
  vec3 a = vec3(1.0, 0.92, 0.25), b = vec3(1.0, 0.48, 0.05), c = vec3(0.80, 0.05, 0.05);
  return x < 0.5 ? mix(a, b, x * 2.0) : mix(b, c, x * 2.0 - 1.0);
}
#endif
void main() {
  vec3 base = u_color;
#if N_CONTACT > 0
  for (int i = 0; i < N_CONTACT; ++i) {
    float d = length(v_xy - u_contact[i].xy);
    float w = 1.0 - smoothstep(0.5 * u_contact_r[i], u_contact_r[i], d);
    float load = u_contact[i].w;
    vec3 hc = load >= 0.0 ? heat(clamp(0.5 * load, 0.0, 1.0)) : vec3(0.15, 0.45, 1.0);
    base = mix(base, hc, w * clamp(1.5 * abs(load), 0.0, 1.0) * 0.9);
  }
#endif
  frag = vec4(clamp(base * v_diffuse + vec3(v_specular), 0.0, 1.0), 1.0);
}
)";
}

const char* kBackgroundVertex = R"(#version 330 core
out float v_y;
void main() {
  vec2 p = vec2((gl_VertexID == 1) ? 3.0 : -1.0, (gl_VertexID == 2) ? 3.0 : -1.0);
  v_y = 0.5 * (p.y + 1.0);
  // On the far plane: drawn after the solids, it fills only what they left.
  gl_Position = vec4(p, 1.0, 1.0);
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

/// A mesh ready for GL: interleaved position/normal floats and triangle indices.
struct MeshData {
  std::vector<float> vertices;
  std::vector<unsigned> indices;
};

/// Triangles of a polygonal mesh with crease-angle normals, in the frame X (the decoration's
/// transform), with the corners that share position and normal merged into one vertex.
MeshData triangles(const SimTK::PolygonalMesh& m, const SimTK::Transform& X) {
  const int nv = m.getNumVertices(), nf = m.getNumFaces();
  std::vector<SimTK::Vec3> fn(nf);  // area-weighted face normals (Newell)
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
  MeshData out;
  std::map<std::array<float, 6>, unsigned> index;
  std::vector<unsigned> corner;
  for (int f = 0; f < nf; ++f) {
    const double area = fn[f].norm();
    if (!(area > 0)) continue;
    const SimTK::Vec3 nf_unit = fn[f] / area;
    const int k = m.getNumVerticesForFace(f);
    corner.clear();
    for (int i = 0; i < k; ++i) {
      const int v = m.getFaceVertex(f, i);
      SimTK::Vec3 n(0);
      for (int g : faces_of[v]) {
        const double ag = fn[g].norm();
        if (ag > 0 && SimTK::dot(fn[g] / ag, nf_unit) > cos_crease) n += fn[g];
      }
      const SimTK::Vec3 p = X * m.getVertexPosition(v), q = X.R() * n.normalize();
      const std::array<float, 6> key = {float(p[0]), float(p[1]), float(p[2]),
                                        float(q[0]), float(q[1]), float(q[2])};
      const auto it = index.find(key);
      if (it != index.end()) {
        corner.push_back(it->second);
        continue;
      }
      const unsigned id = static_cast<unsigned>(out.vertices.size() / 6);
      out.vertices.insert(out.vertices.end(), key.begin(), key.end());
      index.emplace(key, id);
      corner.push_back(id);
    }
    for (int i = 1; i + 1 < k; ++i)
      out.indices.insert(out.indices.end(), {corner[0], corner[i], corner[i + 1]});
  }
  return out;
}

/// Whether a swept bound can show inside the pixel rectangle of a camera.
bool mayShow(const SweptBound& b, const Camera& cam, const Viewport& rect) {
  double x0 = 1e30, x1 = -1e30, y0 = 1e30, y1 = -1e30;
  constexpr int kRim = 16;
  for (int i = 0; i < kRim; ++i) {
    const double a = kTwoPi * i / kRim;
    // The rim polygon lies inside the circle: enlarge it to the circumscribed one.
    const double r = b.radius / std::cos(kPi / kRim);
    for (double z : {b.z0, b.z1}) {
      const SimTK::Vec2 p = cam.project(b.axis + SimTK::Vec3(r * std::cos(a), r * std::sin(a), z));
      x0 = std::min(x0, p[0]);
      x1 = std::max(x1, p[0]);
      y0 = std::min(y0, p[1]);
      y1 = std::max(y1, p[1]);
    }
  }
  return x1 >= rect.x && x0 <= rect.x + rect.w && y1 >= rect.y && y0 <= rect.y + rect.h;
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
  /// The colour buffer: blue, green, red, alpha, top row first (OSMesa copies the frame
  /// into it at glFinish()).
  std::vector<unsigned char> buffer;
  /// The shaded program for one number of contact spots, and its uniforms.
  struct Program {
    GLuint id = 0;
    GLint u_view_proj = -1, u_model = -1, u_color = -1, u_spec = -1, u_to_viewer = -1, u_key = -1,
          u_fill = -1, u_up = -1, u_contact = -1, u_contact_r = -1;
  };
  std::map<int, Program> programs;  ///< by number of contact spots
  GLuint background = 0, empty_vao = 0;
  GLuint fbo = 0, color_rb = 0, depth_rb = 0;
  struct Mesh {
    GLuint vao = 0, vbo = 0, ebo = 0;
    GLsizei count = 0;
  };
  struct Item {
    int item = 0;                       ///< index in the scene
    Mesh fine, coarse;                  ///< full detail, and the coarse mesh for the overview
    int contacts = 0;                   ///< contact spots that colour it
    bool main = true, overview = true;  ///< drawn in the main view, in the overview
    bool in_view = true, in_inset = true;
  };
  std::vector<Item> items;
  /// Indices into items, nearest the viewer first, for the main view and the inset: drawn in
  /// this order, hidden fragments fail the depth test before they are shaded.
  std::vector<int> view_order, inset_order;
  const TrainScene* scene = nullptr;
};

Renderer::Renderer(int width, int height, int samples)
    : w_(width), h_(height), gl_(std::make_unique<Gl>()) {
  if (width < 16 || height < 16 || width > 8192 || height > 8192)
    throw std::invalid_argument("renderer: size must lie in [16, 8192] pixels");
  // llvmpipe's own rasteriser threads compete with the simulation and the encoder for the
  // few cores of a build machine, and cost more than they give (a 1 s DTC run with video
  // took 19 s with them, 8 s without): rasterise on the calling thread, unless the user has
  // set LP_NUM_THREADS. Mesa reads it when the first context is made.
  setenv("LP_NUM_THREADS", "0", 0);
  // BGRA: llvmpipe's native colour format, whose first three bytes are the Image's (bgr24).
  // (OSMESA_RGB, 3 bytes a pixel, would save the copy in render(), but llvmpipe 22.3 draws
  // triangles into it wrongly: only clears come out right.)
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_BGRA,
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
  // Row 0 of the buffer is the top of the image, as in an Image.
  OSMesaPixelStore(OSMESA_Y_UP, 0);
  gl_->background = link(kBackgroundVertex, kBackgroundFragment);
  glGenVertexArrays(1, &gl_->empty_vao);
  compileProgram(0);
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
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, gl_->color_rb);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, gl_->depth_rb);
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
  releaseMeshes();
  glDeleteVertexArrays(1, &gl_->empty_vao);
  if (gl_->fbo) {
    glDeleteFramebuffers(1, &gl_->fbo);
    glDeleteRenderbuffers(1, &gl_->color_rb);
    glDeleteRenderbuffers(1, &gl_->depth_rb);
  }
  for (const auto& p : gl_->programs) glDeleteProgram(p.second.id);
  glDeleteProgram(gl_->background);
  OSMesaDestroyContext(gl_->ctx);
}

void Renderer::compileProgram(int contacts) {
  if (gl_->programs.count(contacts)) return;
  Gl::Program p;
  p.id = link(kVertexShader, fragmentShader(contacts).c_str());
  p.u_view_proj = glGetUniformLocation(p.id, "u_view_proj");
  p.u_model = glGetUniformLocation(p.id, "u_model");
  p.u_color = glGetUniformLocation(p.id, "u_color");
  p.u_spec = glGetUniformLocation(p.id, "u_spec");
  p.u_to_viewer = glGetUniformLocation(p.id, "u_to_viewer");
  p.u_key = glGetUniformLocation(p.id, "u_key");
  p.u_fill = glGetUniformLocation(p.id, "u_fill");
  p.u_up = glGetUniformLocation(p.id, "u_up");
  p.u_contact = glGetUniformLocation(p.id, "u_contact");
  p.u_contact_r = glGetUniformLocation(p.id, "u_contact_r");
  gl_->programs.emplace(contacts, p);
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

void Renderer::releaseMeshes() {
  for (const Gl::Item& it : gl_->items)
    for (const Gl::Mesh* m : {&it.fine, &it.coarse}) {
      glDeleteBuffers(1, &m->vbo);
      glDeleteBuffers(1, &m->ebo);
      glDeleteVertexArrays(1, &m->vao);
    }
  gl_->items.clear();
}

namespace {

void upload(const MeshData& data, GLuint& vao, GLuint& vbo, GLuint& ebo, GLsizei& count) {
  glGenVertexArrays(1, &vao);
  glGenBuffers(1, &vbo);
  glGenBuffers(1, &ebo);
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.vertices.size() * sizeof(float)),
               data.vertices.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(data.indices.size() * sizeof(unsigned)), data.indices.data(),
               GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                        reinterpret_cast<const void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  count = static_cast<GLsizei>(data.indices.size());
}

}  // namespace

void Renderer::setScene(const TrainScene& scene, PartSet parts, PartSet overview_parts) {
  makeCurrent();
  releaseMeshes();
  gl_->scene = &scene;
  for (std::size_t i = 0; i < scene.items().size(); ++i) {
    const SceneItem& it = scene.items()[i];
    if (!parts.has(it.part) && !overview_parts.has(it.part)) continue;
    Gl::Item g;
    g.item = static_cast<int>(i);
    g.contacts = std::min(static_cast<int>(it.contacts.size()), kMaxContacts);
    compileProgram(g.contacts);
    g.main = parts.has(it.part);
    g.overview = overview_parts.has(it.part);
    const SimTK::Transform& X = it.mesh.getTransform();
    upload(triangles(it.mesh.getMesh(), X), g.fine.vao, g.fine.vbo, g.fine.ebo, g.fine.count);
    if (it.coarse.getNumFaces() > 0)
      upload(triangles(it.coarse, X), g.coarse.vao, g.coarse.vbo, g.coarse.ebo, g.coarse.count);
    else
      g.overview = false;
    gl_->items.push_back(g);
  }
  updateVisibility();
}

namespace {

/// Indices of `items` sorted by the distance of their bound's centre to the viewer of `cam`,
/// nearest first.
std::vector<int> nearFirst(const std::vector<SweptBound>& bounds, const Camera& cam) {
  std::vector<int> order(bounds.size());
  std::vector<double> toward(bounds.size());
  const SimTK::Vec3 v = cam.towardsViewer();
  for (std::size_t i = 0; i < bounds.size(); ++i) {
    order[i] = static_cast<int>(i);
    const SweptBound& b = bounds[i];
    toward[i] = SimTK::dot(b.axis + SimTK::Vec3(0, 0, 0.5 * (b.z0 + b.z1)), v);
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return toward[a] > toward[b]; });
  return order;
}

}  // namespace

void Renderer::updateVisibility() {
  if (!gl_->scene) return;
  const Viewport full{0, 0, w_, h_};
  const Viewport& view = view_rect_.w > 0 && view_rect_.h > 0 ? view_rect_ : full;
  std::vector<SweptBound> bounds;
  for (Gl::Item& g : gl_->items) {
    const SweptBound& b = gl_->scene->items()[g.item].bound;
    g.in_view = g.main && mayShow(b, camera_, view);
    g.in_inset = inset_ && g.overview && mayShow(b, inset_camera_, inset_rect_);
    bounds.push_back(b);
  }
  gl_->view_order = nearFirst(bounds, camera_);
  gl_->inset_order = nearFirst(bounds, inset_camera_);
}

void Renderer::render(const SceneFrame& frame, Image& out) {
  if (!gl_->scene) throw std::logic_error("renderer: setScene() first");
  if (frame.X_GB.size() != gl_->scene->items().size())
    throw std::invalid_argument("renderer: frame does not belong to the scene");
  makeCurrent();
  glBindFramebuffer(GL_FRAMEBUFFER, samples_ > 1 ? gl_->fbo : 0);
  glViewport(0, 0, w_, h_);
  const bool part = view_rect_.w > 0 && view_rect_.h > 0;
  if (part) {
    glDisable(GL_SCISSOR_TEST);
    glClearColor(0.80f, 0.82f, 0.86f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glEnable(GL_SCISSOR_TEST);
    glScissor(view_rect_.x, h_ - view_rect_.y - view_rect_.h, view_rect_.w, view_rect_.h);
  }
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glClear(GL_DEPTH_BUFFER_BIT);
  // The solids are closed and wound outwards: their back faces never show.
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  drawItems(frame, camera_, false);
  // The background last, where the depth buffer is still clear: no pixel is shaded twice.
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_FALSE);
  glUseProgram(gl_->background);
  glBindVertexArray(gl_->empty_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glDepthMask(GL_TRUE);
  glDepthFunc(GL_LESS);
  glDisable(GL_SCISSOR_TEST);
  if (inset_) {
    glEnable(GL_SCISSOR_TEST);
    glScissor(inset_rect_.x, h_ - inset_rect_.y - inset_rect_.h, inset_rect_.w, inset_rect_.h);
    glClearColor(0.92f, 0.93f, 0.95f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    drawItems(frame, inset_camera_, true);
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
  // The buffer is top row first and blue first (BGRA): the Image's rows are its pixels
  // without the alpha byte.
  if (out.width() != w_ || out.height() != h_) out.resize(w_, h_);
  const std::size_t n = static_cast<std::size_t>(w_) * h_;
  const unsigned char* src = gl_->buffer.data();
  std::uint8_t* dst = out.data();
  for (std::size_t i = 0; i < n; ++i, src += 4, dst += 3) {
    dst[0] = src[0];
    dst[1] = src[1];
    dst[2] = src[2];
  }
}

void Renderer::setCamera(const Camera& camera, const Viewport& rect) {
  camera_ = camera;
  view_rect_ = rect;
  updateVisibility();
}

void Renderer::setInset(const Camera& camera, const Viewport& rect) {
  inset_ = true;
  inset_camera_ = camera;
  inset_rect_ = rect;
  updateVisibility();
}

void Renderer::drawItems(const SceneFrame& frame, const Camera& camera, bool overview) {
  const TrainScene& scene = *gl_->scene;
  const auto vp = camera.viewProjection();
  const SimTK::Vec3 back = camera.towardsViewer(), right = camera.right(), up = camera.up();
  const SimTK::Vec3 key = (-0.45 * right + 0.65 * up + 0.75 * back).normalize();
  const SimTK::Vec3 fill = (0.7 * right - 0.25 * up + 0.6 * back).normalize();
  for (const auto& entry : gl_->programs) {
    const Gl::Program& p = entry.second;
    glUseProgram(p.id);
    glUniformMatrix4fv(p.u_view_proj, 1, GL_FALSE, vp.data());
    glUniform3f(p.u_to_viewer, float(back[0]), float(back[1]), float(back[2]));
    glUniform3f(p.u_key, float(key[0]), float(key[1]), float(key[2]));
    glUniform3f(p.u_fill, float(fill[0]), float(fill[1]), float(fill[2]));
    glUniform3f(p.u_up, float(up[0]), float(up[1]), float(up[2]));
  }
  GLuint current = 0;
  for (int index : overview ? gl_->inset_order : gl_->view_order) {
    const Gl::Item& g = gl_->items[index];
    if (!(overview ? g.in_inset : g.in_view)) continue;
    const Gl::Mesh& m = overview ? g.coarse : g.fine;
    const SceneItem& it = scene.items()[g.item];
    // The overview is too small for the load colours.
    const Gl::Program& p = gl_->programs.at(overview ? 0 : g.contacts);
    if (p.id != current) {
      glUseProgram(p.id);
      current = p.id;
    }
    glUniformMatrix4fv(p.u_model, 1, GL_FALSE, glMatrix(frame.X_GB[g.item]).data());
    const SimTK::Vec3 c = it.mesh.getColor();
    glUniform3f(p.u_color, float(c[0]), float(c[1]), float(c[2]));
    glUniform1f(p.u_spec, static_cast<float>(it.specular));
    if (!overview && g.contacts > 0) {
      float spots[4 * kMaxContacts] = {};
      float radii[kMaxContacts] = {};
      for (int n = 0; n < g.contacts; ++n) {
        const int ci = it.contacts[n];
        for (int k = 0; k < 3; ++k) spots[4 * n + k] = static_cast<float>(frame.contact_p[ci][k]);
        spots[4 * n + 3] = static_cast<float>(frame.contact_load[ci]);
        radii[n] = static_cast<float>(scene.contacts()[ci].radius);
      }
      glUniform4fv(p.u_contact, g.contacts, spots);
      glUniform1fv(p.u_contact_r, g.contacts, radii);
    }
    glBindVertexArray(m.vao);
    glDrawElements(GL_TRIANGLES, m.count, GL_UNSIGNED_INT, nullptr);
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
