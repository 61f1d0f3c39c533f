// The two GL paths through OSMesa. Only this file includes GL.
#define GL_GLEXT_PROTOTYPES 1
#include "normals/shading/render.h"

#include <dlfcn.h>

#include <algorithm>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include "normals/shading/lighting.h"

namespace normals::shading {
namespace {

// OSMesa is loaded when the first context is made, not linked: it brings LLVM, whose relocations cost every
// run of the program ~70 ms and ~50 MiB at start-up, though only rendering needs it. The functions used are
// pointers of the GL prototypes' types, named like them, so that calls in this namespace reach them.
#define NORMALS_OSMESA_FUNCTIONS(X) \
  X(OSMesaCreateContextExt)         \
  X(OSMesaDestroyContext)           \
  X(OSMesaMakeCurrent)              \
  X(OSMesaPixelStore)               \
  X(glAttachShader)                 \
  X(glBindBuffer)                   \
  X(glBufferData)                   \
  X(glClear)                        \
  X(glClearColor)                   \
  X(glColorPointer)                 \
  X(glCompileShader)                \
  X(glCreateProgram)                \
  X(glCreateShader)                 \
  X(glDeleteBuffers)                \
  X(glDeleteProgram)                \
  X(glDeleteShader)                 \
  X(glDisable)                      \
  X(glDisableClientState)           \
  X(glDrawArrays)                   \
  X(glDrawRangeElements)            \
  X(glEnable)                       \
  X(glEnableClientState)            \
  X(glFinish)                       \
  X(glGenBuffers)                   \
  X(glGetProgramInfoLog)            \
  X(glGetProgramiv)                 \
  X(glGetShaderInfoLog)             \
  X(glGetShaderiv)                  \
  X(glGetUniformLocation)           \
  X(glLightModelfv)                 \
  X(glLightModeli)                  \
  X(glLightf)                       \
  X(glLightfv)                      \
  X(glLineWidth)                    \
  X(glLinkProgram)                  \
  X(glLoadMatrixd)                  \
  X(glMaterialf)                    \
  X(glMaterialfv)                   \
  X(glMatrixMode)                   \
  X(glNormalPointer)                \
  X(glPointSize)                    \
  X(glPolygonOffset)                \
  X(glPopAttrib)                    \
  X(glPushAttrib)                   \
  X(glShadeModel)                   \
  X(glShaderSource)                 \
  X(glUniform1f)                    \
  X(glUniform4f)                    \
  X(glUseProgram)                   \
  X(glVertexPointer)                \
  X(glViewport)
#define NORMALS_DECLARE(name) decltype(&::name) name = nullptr;
NORMALS_OSMESA_FUNCTIONS(NORMALS_DECLARE)
#undef NORMALS_DECLARE

void load_osmesa() {
  static std::once_flag once;
  static std::string failure;
  std::call_once(once, [] {
    void* library = ::dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_LOCAL);
    if (!library) library = ::dlopen("libOSMesa.so", RTLD_NOW | RTLD_LOCAL);
    if (!library) {
      const char* why = ::dlerror();
      failure = std::string("OSMesa: cannot load libOSMesa.so.8 (Debian package libosmesa6): ") + (why ? why : "");
      return;
    }
    using GetProcAddress = OSMESAproc (*)(const char*);
    const auto get_proc_address = reinterpret_cast<GetProcAddress>(::dlsym(library, "OSMesaGetProcAddress"));
    const auto find = [&](const char* name) -> void* {
      if (void* symbol = ::dlsym(library, name)) return symbol;
      return get_proc_address ? reinterpret_cast<void*>(get_proc_address(name)) : nullptr;
    };
#define NORMALS_LOAD(name)                              \
  name = reinterpret_cast<decltype(name)>(find(#name)); \
  if (!name && failure.empty()) failure = "OSMesa: no function " #name;
    NORMALS_OSMESA_FUNCTIONS(NORMALS_LOAD)
#undef NORMALS_LOAD
  });
  if (!failure.empty()) throw std::runtime_error(failure);
}

}  // namespace

// An OSMesa context current on an RGBA8 buffer, top row first; released on destruction.
struct OffscreenRenderer::Context {
  Context(int width, int height)
      : width_(width), height_(height), buffer_(static_cast<std::size_t>(width) * height * 4) {
    load_osmesa();
    context_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (!context_) throw std::runtime_error("OSMesa: cannot create a context");
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
      OSMesaDestroyContext(context_);
      throw std::runtime_error("OSMesa: cannot make the context current");
    }
    OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 at the top, as PNG stores it
  }
  ~Context() { OSMesaDestroyContext(context_); }
  void make_current() {
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_))
      throw std::runtime_error("OSMesa: cannot make the context current");
  }
  Image image() {
    glFinish();
    return {width_, height_, buffer_};
  }

  int width_, height_;
  OSMesaContext context_;
  std::vector<std::uint8_t> buffer_;
};

namespace {

std::array<GLfloat, 4> rgba(const Rgba& c) {
  return {static_cast<GLfloat>(c[0]), static_cast<GLfloat>(c[1]), static_cast<GLfloat>(c[2]),
          static_cast<GLfloat>(c[3])};
}

const Rgba black{0, 0, 0, 1};

void begin_frame(const Scene& scene) {
  glViewport(0, 0, scene.camera.width, scene.camera.height);
  glClearColor(static_cast<GLfloat>(scene.background[0]), static_cast<GLfloat>(scene.background[1]),
               static_cast<GLfloat>(scene.background[2]), static_cast<GLfloat>(scene.background[3]));
  glEnable(GL_DEPTH_TEST);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const Matrix4 projection = projection_matrix(scene.camera);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(projection.data());
  glMatrixMode(GL_MODELVIEW);
}

// Draws from buffer objects: Mesa's fixed function scans client-side index arrays on every draw (3x slower).
template <class Data>
void upload(GLenum target, GLuint buffer, const Data& data) {
  glBindBuffer(target, buffer);
  glBufferData(target, static_cast<GLsizeiptr>(data.size() * sizeof(data[0])), data.data(), GL_STREAM_DRAW);
}

void draw_triangles(const DrawableObject& object) {
  GLuint buffers[3];
  glGenBuffers(3, buffers);
  upload(GL_ARRAY_BUFFER, buffers[0], object.positions);
  glEnableClientState(GL_VERTEX_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, nullptr);
  upload(GL_ARRAY_BUFFER, buffers[1], object.normals);
  glEnableClientState(GL_NORMAL_ARRAY);
  glNormalPointer(GL_FLOAT, 0, nullptr);
  GLuint color_buffer = 0;
  if (!object.colors.empty()) {
    glGenBuffers(1, &color_buffer);
    upload(GL_ARRAY_BUFFER, color_buffer, object.colors);
    glEnableClientState(GL_COLOR_ARRAY);
    glColorPointer(4, GL_FLOAT, 0, nullptr);
  }
  upload(GL_ELEMENT_ARRAY_BUFFER, buffers[2], object.triangles);
  glDrawRangeElements(GL_TRIANGLES, 0, static_cast<GLuint>(object.positions.size() - 1),
                      static_cast<GLsizei>(object.triangles.size()), GL_UNSIGNED_INT, nullptr);
  glDisableClientState(GL_NORMAL_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
  if (color_buffer) {
    glDisableClientState(GL_COLOR_ARRAY);
    glDeleteBuffers(1, &color_buffer);
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
  glDeleteBuffers(3, buffers);
}

// Points with a colour each, as `mode` (GL_LINES, GL_POINTS), unlit, by the fixed function.
void draw_unlit(GLenum mode, const std::vector<Vec3f>& points, const std::vector<std::array<float, 4>>& colors) {
  if (points.empty()) return;
  GLuint buffers[2];
  glGenBuffers(2, buffers);
  upload(GL_ARRAY_BUFFER, buffers[0], points);
  glEnableClientState(GL_VERTEX_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, nullptr);
  upload(GL_ARRAY_BUFFER, buffers[1], colors);
  glEnableClientState(GL_COLOR_ARRAY);
  glColorPointer(4, GL_FLOAT, 0, nullptr);
  glDrawArrays(mode, 0, static_cast<GLsizei>(points.size()));
  glDisableClientState(GL_COLOR_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glDeleteBuffers(2, buffers);
}

bool has_overlay(const DrawableObject& object) {
  return !object.line_points.empty() || !object.mark_points.empty();
}

// Lines and marks over the surface, sized for the image (visible at 1024 pixels, not blotting out 256).
void draw_overlay(const DrawableObject& object, int image_height) {
  if (!has_overlay(object)) return;
  glDisable(GL_LIGHTING);
  glLineWidth(std::max(1.0f, static_cast<float>(image_height) / 400));
  draw_unlit(GL_LINES, object.line_points, object.line_colors);
  glPointSize(std::max(3.0f, static_cast<float>(image_height) / 100));
  draw_unlit(GL_POINTS, object.mark_points, object.mark_colors);
}

// The surface pushed back in depth so that lines and marks on it win the depth test; it changes no colour.
void draw_surface(const DrawableObject& object) {
  if (has_overlay(object)) {
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1, 1);
  }
  draw_triangles(object);
  glDisable(GL_POLYGON_OFFSET_FILL);
}

void render_fixed_function(const Scene& scene, const EffectPlan& plan, std::span<const DrawableObject> objects) {
  begin_frame(scene);
  const Matrix4 view = view_matrix(scene.camera);
  // Lights are transformed by the modelview current when their position is set, as GL does it.
  for (const LightPlan& l : plan.lights) {
    const Light& light = scene.lights[static_cast<std::size_t>(l.index)];
    const GLenum id = GL_LIGHT0 + static_cast<GLenum>(l.index);
    // A default position or spot direction is GL's initial state: set under the identity, in eye space.
    glLoadMatrixd(position_space(light) == LightSpace::world ? view.data() : identity_matrix().data());
    const std::array<double, 4> p = light_position(light);
    const std::array<GLfloat, 4> position{static_cast<GLfloat>(p[0]), static_cast<GLfloat>(p[1]),
                                          static_cast<GLfloat>(p[2]), static_cast<GLfloat>(p[3])};
    glLightfv(id, GL_POSITION, position.data());
    glLightfv(id, GL_AMBIENT, rgba(l.ambient ? light.ambient : black).data());
    glLightfv(id, GL_DIFFUSE, rgba(l.diffuse ? light.diffuse : black).data());
    glLightfv(id, GL_SPECULAR, rgba(l.specular ? light.specular : black).data());
    if (l.spot) {
      glLoadMatrixd(spot_direction_space(light) == LightSpace::world ? view.data() : identity_matrix().data());
      const Vec3d d = light_spot_direction(light);
      const GLfloat direction[3] = {static_cast<GLfloat>(d.x), static_cast<GLfloat>(d.y), static_cast<GLfloat>(d.z)};
      glLightfv(id, GL_SPOT_DIRECTION, direction);
      glLightf(id, GL_SPOT_CUTOFF, static_cast<GLfloat>(light.spot_cutoff));
      glLightf(id, GL_SPOT_EXPONENT, static_cast<GLfloat>(light.spot_exponent));
    }
    if (l.attenuated) {
      glLightf(id, GL_CONSTANT_ATTENUATION, static_cast<GLfloat>(light.constant_attenuation));
      glLightf(id, GL_LINEAR_ATTENUATION, static_cast<GLfloat>(light.linear_attenuation));
      glLightf(id, GL_QUADRATIC_ATTENUATION, static_cast<GLfloat>(light.quadratic_attenuation));
    }
    glEnable(id);
  }
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, rgba(plan.global_ambient ? scene.global_ambient : black).data());
  glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, plan.local_viewer ? GL_TRUE : GL_FALSE);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, plan.two_sided ? GL_TRUE : GL_FALSE);
  glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, plan.separate_specular ? GL_SEPARATE_SPECULAR_COLOR : GL_SINGLE_COLOR);
  glEnable(GL_LIGHTING);
  glEnable(GL_NORMALIZE);  // non-uniform scales: (M^-1)^T n is not unit
  glShadeModel(plan.shading == ShadingMode::flat ? GL_FLAT : GL_SMOOTH);
  for (const DrawableObject& object : objects) {
    glLoadMatrixd(multiply(view, object.model).data());
    if (object.colors.empty())
      glEnable(GL_LIGHTING);
    else
      glDisable(GL_LIGHTING);
    for (const auto& [face, material] : {std::pair{GLenum(GL_FRONT), &object.front}, {GLenum(GL_BACK), &object.back}}) {
      glMaterialfv(face, GL_AMBIENT, rgba(material->ambient).data());
      glMaterialfv(face, GL_DIFFUSE, rgba(material->diffuse).data());
      glMaterialfv(face, GL_SPECULAR, rgba(plan.specular ? material->specular : black).data());
      glMaterialfv(face, GL_EMISSION, rgba(plan.emission ? material->emission : black).data());
      glMaterialf(face, GL_SHININESS, static_cast<GLfloat>(material->shininess));
    }
    draw_surface(object);
    draw_overlay(object, scene.camera.height);
  }
}

GLuint compile(GLenum kind, const std::string& source) {
  const GLuint shader = glCreateShader(kind);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("GLSL compile error: ") + log + "\n" + source);
  }
  return shader;
}

void set_vec(GLuint program, const std::string& name, const Rgba& c) {
  glUniform4f(glGetUniformLocation(program, name.c_str()), static_cast<GLfloat>(c[0]), static_cast<GLfloat>(c[1]),
              static_cast<GLfloat>(c[2]), static_cast<GLfloat>(c[3]));
}

void set_material(GLuint program, const std::string& prefix, const Material& m) {
  set_vec(program, prefix + ".ambient", m.ambient);
  set_vec(program, prefix + ".diffuse", m.diffuse);
  set_vec(program, prefix + ".specular", m.specular);
  set_vec(program, prefix + ".emission", m.emission);
  glUniform1f(glGetUniformLocation(program, (prefix + ".shininess").c_str()), static_cast<GLfloat>(m.shininess));
}

void render_shader(const Scene& scene, const EffectPlan& plan, std::span<const DrawableObject> objects) {
  const GLuint program = glCreateProgram();
  const GLuint vertex = compile(GL_VERTEX_SHADER, vertex_shader_source(plan));
  const GLuint fragment = compile(GL_FRAGMENT_SHADER, fragment_shader_source(plan));
  glAttachShader(program, vertex);
  glAttachShader(program, fragment);
  glLinkProgram(program);
  glDeleteShader(vertex);  // freed with the program
  glDeleteShader(fragment);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("GLSL link error: ") + log);
  }
  glUseProgram(program);
  begin_frame(scene);
  const LightingSetup setup = eye_space_lighting(scene);
  for (const LightPlan& l : plan.lights) {
    const EyeLight& light = setup.lights[static_cast<std::size_t>(l.index)];
    const std::string n = "light" + std::to_string(l.index);
    set_vec(program, n + "_position", {light.position[0], light.position[1], light.position[2], light.position[3]});
    set_vec(program, n + "_ambient", light.ambient);
    set_vec(program, n + "_diffuse", light.diffuse);
    set_vec(program, n + "_specular", light.specular);
    set_vec(program, n + "_spot",
            {light.spot_direction.x, light.spot_direction.y, light.spot_direction.z, light.cos_cutoff});
    set_vec(program, n + "_attenuation", {light.constant, light.linear, light.quadratic, light.spot_exponent});
  }
  set_vec(program, "global_ambient", scene.global_ambient);
  const Matrix4 view = view_matrix(scene.camera);
  for (const DrawableObject& object : objects) {
    glLoadMatrixd(multiply(view, object.model).data());
    set_material(program, "front_material", object.front);
    set_material(program, "back_material", object.back);
    draw_surface(object);
    if (has_overlay(object)) {
      glUseProgram(0);
      draw_overlay(object, scene.camera.height);
      glUseProgram(program);
    }
  }
  glUseProgram(0);
  glDeleteProgram(program);
}

}  // namespace

OffscreenRenderer::OffscreenRenderer(int width, int height) : context_(std::make_unique<Context>(width, height)) {}

OffscreenRenderer::~OffscreenRenderer() = default;

Image OffscreenRenderer::render(const Scene& scene, const EffectPlan& plan, std::span<const DrawableObject> objects,
                                RenderPath path) {
  if (scene.camera.width != context_->width_ || scene.camera.height != context_->height_)
    throw std::invalid_argument("render: the camera's size is not the renderer's");
  // Objects drawn in colours of their own are not lit: what the fixed function lacks does not matter to them.
  const bool lit =
      std::any_of(objects.begin(), objects.end(), [](const DrawableObject& o) { return o.colors.empty(); });
  if (path == RenderPath::fixed_function && lit && plan.per_pixel)
    throw std::invalid_argument("the fixed-function path has no per-pixel (phong) shading: use the shader path");
  if (path == RenderPath::fixed_function && lit && plan.specular && plan.specular_model == SpecularModel::phong)
    throw std::invalid_argument("the fixed-function path computes blinn (n.h) specular only: use the shader path");
  if (scene.lights.size() > 8) throw std::invalid_argument("at most 8 lights (GL_MAX_LIGHTS)");
  context_->make_current();
  // Every frame starts from GL's default state, so that nothing set by one frame leaks into the next.
  glPushAttrib(GL_ALL_ATTRIB_BITS);
  if (path == RenderPath::fixed_function)
    render_fixed_function(scene, plan, objects);
  else
    render_shader(scene, plan, objects);
  glPopAttrib();
  return context_->image();
}

Image render(const Scene& scene, const EffectPlan& plan, std::span<const DrawableObject> objects, RenderPath path) {
  OffscreenRenderer renderer(scene.camera.width, scene.camera.height);
  return renderer.render(scene, plan, objects, path);
}

}  // namespace normals::shading
