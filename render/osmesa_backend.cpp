#include "render/osmesa_backend.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <dlfcn.h>

#include <algorithm>
#include <cstddef>
#include <mutex>
#include <stdexcept>

namespace wmsim::render {

namespace {

// OSMesa is loaded when the first backend is made, not when the program starts: the library
// pulls in LLVM, whose loading and relocation cost a run or a sweep that never renders about
// 60 ms and 45 MB. The headers give each function's type; the library gives its address.
// clang-format off
#define WMSIM_OSMESA_FUNCTIONS(X) \
  X(OSMesaCreateContextAttribs) X(OSMesaDestroyContext) X(OSMesaGetCurrentContext) X(OSMesaMakeCurrent) \
  X(glAttachShader) X(glBindAttribLocation) X(glBindBuffer) X(glBindFramebuffer) X(glBindTexture) \
  X(glBlendFuncSeparate) X(glBufferData) X(glBufferSubData) X(glCheckFramebufferStatus) X(glClear) \
  X(glClearColor) X(glCompileShader) X(glCreateProgram) X(glCreateShader) X(glDeleteShader) X(glDisable) \
  X(glDrawArrays) X(glEnable) X(glEnableVertexAttribArray) X(glFramebufferTexture2D) X(glGenBuffers) \
  X(glGenFramebuffers) X(glGenTextures) X(glGetError) X(glGetProgramiv) X(glGetShaderInfoLog) X(glGetUniformLocation) \
  X(glGetShaderiv) X(glGetString) X(glLinkProgram) X(glPixelStorei) X(glReadPixels) X(glScissor) \
  X(glShaderSource) X(glTexImage2D) X(glTexParameteri) X(glTexSubImage2D) X(glUniform1i) X(glUniform2f) \
  X(glUseProgram) X(glVertexAttribPointer) X(glViewport)
// clang-format on

struct OsmesaApi {
#define WMSIM_OSMESA_POINTER(name) decltype(&::name) name = nullptr;
  WMSIM_OSMESA_FUNCTIONS(WMSIM_OSMESA_POINTER)
#undef WMSIM_OSMESA_POINTER
};
OsmesaApi api;

// Fills `api` once; throws std::runtime_error (each time it is asked) when the library or one of
// its functions cannot be found.
void load_api() {
  static std::once_flag once;
  static std::string error;
  std::call_once(once, [] {
    void* lib = nullptr;
    for (const char* name : {WMSIM_OSMESA_SONAME, WMSIM_OSMESA_LIBRARY}) {
      if ((lib = dlopen(name, RTLD_NOW | RTLD_LOCAL)) != nullptr) break;
    }
    if (!lib) {
      const char* why = dlerror();
      error = std::string("OSMesa: cannot load " WMSIM_OSMESA_SONAME ": ") + (why ? why : "unknown reason") +
              " (install libosmesa6)";
      return;
    }
#define WMSIM_OSMESA_LOOKUP(name)                                     \
  api.name = reinterpret_cast<decltype(api.name)>(dlsym(lib, #name)); \
  if (!api.name && error.empty()) error = "OSMesa: the library lacks " #name;
    WMSIM_OSMESA_FUNCTIONS(WMSIM_OSMESA_LOOKUP)
#undef WMSIM_OSMESA_LOOKUP
  });
  if (!error.empty()) throw std::runtime_error(error);
}

const char* const kVertexShader = R"(#version 120
attribute vec2 position;
attribute vec4 shape;
attribute vec4 colour;
attribute float kind;
uniform vec2 to_ndc;
varying vec4 v_shape;
varying vec4 v_colour;
varying float v_kind;
void main() {
  v_shape = shape;
  v_colour = colour;
  v_kind = kind;
  gl_Position = vec4(position * to_ndc - 1.0, 0.0, 1.0);
}
)";

// Coverage as render/mesh.cpp's coverage() computes it: box-filtered distance to the shape.
const char* const kFragmentShader = R"(#version 120
uniform sampler2D atlas;
varying vec4 v_shape;
varying vec4 v_colour;
varying float v_kind;
float band(float d, float h) { return max(0.0, min(d + 0.5, h) - max(d - 0.5, -h)); }
float span(float x, float len) { return max(0.0, min(x + 0.5, len) - max(x - 0.5, 0.0)); }
void main() {
  float c;
  if (v_kind < 0.5) c = texture2D(atlas, v_shape.xy).a;
  else if (v_kind < 1.5) c = band(length(v_shape.xy), v_shape.z);
  else if (v_kind < 2.5) c = min(band(abs(v_shape.y), v_shape.w), 1.0) * min(span(v_shape.x, v_shape.z), 1.0);
  else c = band(abs(length(v_shape.xy) - v_shape.z), v_shape.w);
  gl_FragColor = vec4(v_colour.rgb, v_colour.a * min(c, 1.0));
}
)";

enum Attribute : GLuint { kPosition = 0, kShape = 1, kColour = 2, kKind = 3 };

GLuint compile(GLenum type, const char* source) {
  const GLuint s = api.glCreateShader(type);
  api.glShaderSource(s, 1, &source, nullptr);
  api.glCompileShader(s);
  GLint ok = 0;
  api.glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    api.glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("OSMesa: shader does not compile: ") + log);
  }
  return s;
}

}  // namespace

struct OsmesaBackend::Gl {
  OSMesaContext context = nullptr;
  std::uint8_t window[4 * 4 * 4] = {};  // OSMesa's own buffer: unused, drawing goes to the FBO
  GLuint atlas = 0;
  GLuint target = 0;  // the frame's colour texture
  GLuint framebuffer = 0;
  GLuint vertices = 0;  // buffer object: llvmpipe draws from one about 2.5x faster than from client arrays
  GLuint program = 0;
  std::size_t vertex_capacity = 0;  // bytes allocated for `vertices`
  ~Gl() {
    if (context) api.OSMesaDestroyContext(context);
  }
};

OsmesaBackend::OsmesaBackend(int width, int height, const std::string& font_path)
    : width_(width), height_(height), gl_(std::make_unique<Gl>()), atlas_(font_path), mesh_(atlas_) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    throw std::invalid_argument("OsmesaBackend: frame size must be 1 to 16384 px each way");
  load_api();
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_ACCUM_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_COMPAT_PROFILE,
                            0};
  gl_->context = api.OSMesaCreateContextAttribs(attributes, nullptr);
  if (!gl_->context) throw std::runtime_error("OSMesa: cannot create an off-screen GL context");
  make_current();

  // The render target: an RGBA texture, so that a frame can start from the static picture by
  // texture upload (a copy) rather than by drawing.
  api.glGenTextures(1, &gl_->target);
  api.glBindTexture(GL_TEXTURE_2D, gl_->target);
  api.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  api.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  api.glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  api.glGenFramebuffers(1, &gl_->framebuffer);
  api.glBindFramebuffer(GL_FRAMEBUFFER, gl_->framebuffer);
  api.glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, gl_->target, 0);
  if (api.glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("OSMesa: the off-screen framebuffer is incomplete");

  api.glViewport(0, 0, width, height);
  api.glDisable(GL_DEPTH_TEST);
  api.glDisable(GL_CULL_FACE);
  api.glEnable(GL_BLEND);
  // Straight alpha "over" for colour; the target stays opaque.
  api.glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);

  api.glGenTextures(1, &gl_->atlas);
  api.glBindTexture(GL_TEXTURE_2D, gl_->atlas);
  api.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  api.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  api.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  api.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  api.glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  api.glPixelStorei(GL_PACK_ALIGNMENT, 1);

  const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader), fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
  gl_->program = api.glCreateProgram();
  api.glAttachShader(gl_->program, vs);
  api.glAttachShader(gl_->program, fs);
  api.glBindAttribLocation(gl_->program, kPosition, "position");
  api.glBindAttribLocation(gl_->program, kShape, "shape");
  api.glBindAttribLocation(gl_->program, kColour, "colour");
  api.glBindAttribLocation(gl_->program, kKind, "kind");
  api.glLinkProgram(gl_->program);
  api.glDeleteShader(vs);
  api.glDeleteShader(fs);
  GLint linked = 0;
  api.glGetProgramiv(gl_->program, GL_LINK_STATUS, &linked);
  if (!linked) throw std::runtime_error("OSMesa: the shader program does not link");
  api.glUseProgram(gl_->program);
  api.glUniform1i(api.glGetUniformLocation(gl_->program, "atlas"), 0);
  // Pixel coordinates with y down mapped onto GL's rows bottom first: row 0 in memory is then
  // the top of the picture, as images and video frames store it.
  api.glUniform2f(api.glGetUniformLocation(gl_->program, "to_ndc"), 2.0f / static_cast<float>(width),
                  2.0f / static_cast<float>(height));

  api.glGenBuffers(1, &gl_->vertices);
  api.glBindBuffer(GL_ARRAY_BUFFER, gl_->vertices);
  constexpr GLsizei stride = sizeof(Vertex);
  auto at = [](std::size_t offset) { return reinterpret_cast<const void*>(offset); };
  api.glVertexAttribPointer(kPosition, 2, GL_FLOAT, GL_FALSE, stride, at(offsetof(Vertex, x)));
  api.glVertexAttribPointer(kShape, 4, GL_FLOAT, GL_FALSE, stride, at(offsetof(Vertex, s)));
  api.glVertexAttribPointer(kColour, 4, GL_UNSIGNED_BYTE, GL_TRUE, stride, at(offsetof(Vertex, colour)));
  api.glVertexAttribPointer(kKind, 1, GL_UNSIGNED_BYTE, GL_FALSE, stride, at(offsetof(Vertex, kind)));
  for (const GLuint a : {kPosition, kShape, kColour, kKind}) api.glEnableVertexAttribArray(a);
  if (api.glGetError() != GL_NO_ERROR) throw std::runtime_error("OSMesa: GL state setup failed");

  static_rgba_.assign(frame_bytes(PixelFormat::rgba, width, height), 0);
  for (std::size_t i = 3; i < static_rgba_.size(); i += 4) static_rgba_[i] = 255;
  batches_.reserve(16);
  batches_.push_back({});
}

OsmesaBackend::~OsmesaBackend() = default;

void OsmesaBackend::make_current() {
  if (!api.OSMesaMakeCurrent(gl_->context, gl_->window, GL_UNSIGNED_BYTE, 4, 4))
    throw std::runtime_error("OSMesa: cannot make the context current");
}

std::string OsmesaBackend::renderer() const {
  const auto* s = reinterpret_cast<const char*>(api.glGetString(GL_RENDERER));
  return s ? s : "";
}

void OsmesaBackend::begin_static(Rgba background) {
  in_static_ = true;
  background_ = background;
  mesh_.clear();
  batches_.assign(1, {});
}

void OsmesaBackend::begin_frame() {
  in_static_ = false;
  mesh_.clear();
  batches_.assign(1, {});
}

void OsmesaBackend::set_clip(int x0, int y0, int x1, int y1) {
  if (x1 < x0 || y1 < y0) throw std::invalid_argument("set_clip: the rectangle is inverted");
  Batch b;
  b.first = mesh_.vertices().size();
  b.clipped = true;
  b.x0 = x0;
  b.y0 = y0;
  b.x1 = x1;
  b.y1 = y1;
  if (batches_.back().first == b.first)
    batches_.back() = b;
  else
    batches_.push_back(b);
}

void OsmesaBackend::reset_clip() {
  Batch b;
  b.first = mesh_.vertices().size();
  if (batches_.back().first == b.first)
    batches_.back() = b;
  else
    batches_.push_back(b);
}

void OsmesaBackend::fill_circle(Px c, float r, Rgba colour) { mesh_.fill_circle(c, r, colour); }
void OsmesaBackend::stroke_circle(Px c, float r, float w, Rgba colour) { mesh_.stroke_circle(c, r, w, colour); }
void OsmesaBackend::stroke_arc(Px c, float r, float a0, float a1, float w, Rgba colour) {
  mesh_.stroke_arc(c, r, a0, a1, w, colour);
}
void OsmesaBackend::line(Px a, Px b, float w, Rgba colour) { mesh_.line(a, b, w, colour); }
void OsmesaBackend::fill_polygon(std::span<const Px> p, Rgba colour) { mesh_.fill_polygon(p, colour); }
void OsmesaBackend::stroke_polyline(std::span<const Px> p, bool closed, float w, Rgba colour) {
  mesh_.stroke_polyline(p, closed, w, colour);
}
void OsmesaBackend::fill_dots(std::span<const Px> c, float r, Rgba colour) { mesh_.fill_dots(c, r, colour); }
void OsmesaBackend::text(Px b, std::string_view s, float size, Rgba colour, TextAlign align) {
  mesh_.text(b, s, size, colour, align);
}
float OsmesaBackend::text_width(std::string_view s, float size) { return mesh_.text_width(s, size); }

void OsmesaBackend::draw(const Mesh& mesh, const std::vector<Batch>& batches) {
  if (atlas_.take_changed()) {
    api.glBindTexture(GL_TEXTURE_2D, gl_->atlas);
    api.glTexImage2D(GL_TEXTURE_2D, 0, GL_ALPHA8, Atlas::kWidth, Atlas::kHeight, 0, GL_ALPHA, GL_UNSIGNED_BYTE,
                     atlas_.pixels());
  }
  api.glBindTexture(GL_TEXTURE_2D, gl_->atlas);
  const auto v = mesh.vertices();
  last_triangles_ = v.size() / 3;
  if (v.empty()) return;
  // The attribute pointers set up once point into this buffer; it only ever grows, so a frame
  // costs a copy and no allocation.
  const std::size_t bytes = v.size() * sizeof(Vertex);
  if (bytes > gl_->vertex_capacity) {
    gl_->vertex_capacity = std::max(bytes, 2 * gl_->vertex_capacity);
    api.glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(gl_->vertex_capacity), nullptr, GL_STREAM_DRAW);
  }
  api.glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), v.data());
  for (std::size_t i = 0; i < batches.size(); ++i) {
    const Batch& b = batches[i];
    const std::size_t end = i + 1 < batches.size() ? batches[i + 1].first : v.size();
    if (end <= b.first) continue;
    if (b.clipped) {
      api.glEnable(GL_SCISSOR_TEST);
      // Rows count from the top in memory, which is GL's bottom: y maps directly.
      api.glScissor(b.x0, b.y0, b.x1 - b.x0, b.y1 - b.y0);
    } else {
      api.glDisable(GL_SCISSOR_TEST);
    }
    api.glDrawArrays(GL_TRIANGLES, static_cast<GLint>(b.first), static_cast<GLsizei>(end - b.first));
  }
  api.glDisable(GL_SCISSOR_TEST);
}

void OsmesaBackend::end_static() {
  if (!in_static_) throw std::logic_error("end_static() without begin_static()");
  if (api.OSMesaGetCurrentContext() != gl_->context) make_current();
  api.glClearColor(background_.r / 255.0f, background_.g / 255.0f, background_.b / 255.0f, 1.0f);
  api.glClear(GL_COLOR_BUFFER_BIT);
  draw(mesh_, batches_);
  api.glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, static_rgba_.data());
  if (const GLenum e = api.glGetError(); e != GL_NO_ERROR)
    throw std::runtime_error("OpenGL error " + std::to_string(e) + " while drawing the static picture");
  in_static_ = false;
  mesh_.clear();
  batches_.assign(1, {});
}

void OsmesaBackend::read_pixels(std::span<std::uint8_t> out, PixelFormat format) {
  const std::size_t bytes = frame_bytes(format, width_, height_);
  if (out.size() != bytes)
    throw std::invalid_argument("read_pixels: buffer holds " + std::to_string(out.size()) + " bytes, the frame needs " +
                                std::to_string(bytes));
  if (in_static_) throw std::logic_error("read_pixels() inside begin_static() ... end_static()");
  if (api.OSMesaGetCurrentContext() != gl_->context) make_current();
  api.glBindTexture(GL_TEXTURE_2D, gl_->target);
  api.glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, static_rgba_.data());
  draw(mesh_, batches_);
  // RGBA is the target's own layout: Mesa copies rows instead of converting pixels.
  const GLenum layout = format == PixelFormat::rgba ? GL_RGBA : format == PixelFormat::bgr ? GL_BGR : GL_RGB;
  api.glReadPixels(0, 0, width_, height_, layout, GL_UNSIGNED_BYTE, out.data());
  if (const GLenum e = api.glGetError(); e != GL_NO_ERROR)
    throw std::runtime_error("OpenGL error " + std::to_string(e) + " while drawing a frame");
}

}  // namespace wmsim::render
