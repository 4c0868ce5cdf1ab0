// EGL context (no X server) and the GL 3.3 core drawing of the renderer's meshes.
#define GL_GLEXT_PROTOTYPES 1
#define EGL_EGLEXT_PROTOTYPES 1
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>

#include "gl_scene.h"

namespace sekiryu::post::render {
namespace {

const char* kVertex = R"(#version 330 core
layout(location = 0) in vec3 pos;
layout(location = 1) in vec3 nrm;
layout(location = 2) in vec3 col;
uniform mat4 mvp;
out vec3 v_n;
out vec3 v_c;
void main() {
  gl_Position = mvp * vec4(pos, 1.0);
  v_n = nrm;
  v_c = col;
})";
const char* kFragment = R"(#version 330 core
in vec3 v_n;
in vec3 v_c;
uniform vec3 light;
uniform float shade_floor;
out vec4 frag;
void main() {
  float s = max(dot(normalize(v_n), light), 0.0);
  frag = vec4(v_c * (shade_floor + (1.0 - shade_floor) * s), 1.0);
})";

// One context per process, made on first use and kept: a series reuses it frame after frame.
class Context {
 public:
  static Context& get() {
    static Context c;
    if (!c.error_.empty()) throw std::runtime_error(c.error_);
    return c;
  }
  const std::string& name() const { return name_; }
  GLuint program() const { return program_; }
  // The context is current on the thread that made it; a draw from another thread takes it over.
  void make_current() const {
    if (eglGetCurrentContext() != context_ && !eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      throw std::runtime_error("off-screen rendering: eglMakeCurrent failed");
  }

 private:
  Context() {
    try {
      open();
    } catch (const std::exception& e) {
      error_ = std::string("off-screen rendering: ") + e.what();
    }
  }

  // Tries a display: initialise, pick a config-less GL 3.3 core context, make it current.
  bool try_display(EGLDisplay d, const std::string& how) {
    if (d == EGL_NO_DISPLAY) return false;
    EGLint major = 0, minor = 0;
    if (!eglInitialize(d, &major, &minor)) return false;
    if (!eglBindAPI(EGL_OPENGL_API)) {
      eglTerminate(d);
      return false;
    }
    const EGLint attrs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    EGLContext ctx = eglCreateContext(d, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attrs);
    if (ctx == EGL_NO_CONTEXT || !eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
      if (ctx != EGL_NO_CONTEXT) eglDestroyContext(d, ctx);
      eglTerminate(d);
      return false;
    }
    display_ = d;
    context_ = ctx;
    const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    // The platform and the EGL vendor say which EGL was used: NVIDIA's device platform or Mesa.
    const char* vendor = eglQueryString(d, EGL_VENDOR);
    name_ = std::string(r ? r : "unknown GL") + " via EGL " + how + " (EGL vendor " + (vendor ? vendor : "unknown") + ")";
    return true;
  }

  void open() {
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    const std::string ext = client ? client : "";
    const char* force = std::getenv("SEKIRYU_EGL_PLATFORM");  // "device" or "surfaceless"
    const std::string want = force ? force : "";
    auto get_platform = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    bool ok = false;
    // A GPU's own EGL device first (NVIDIA); Mesa's software device is left to surfaceless.
    if (!ok && want != "surfaceless" && get_platform && query_devices &&
        ext.find("EGL_EXT_platform_device") != std::string::npos) {
      EGLDeviceEXT devs[16];
      EGLint n = 0;
      if (query_devices(16, devs, &n))
        for (EGLint i = 0; i < n && !ok; ++i) {
          EGLDisplay d = get_platform(EGL_PLATFORM_DEVICE_EXT, devs[i], nullptr);
          if (d == EGL_NO_DISPLAY) continue;
          EGLint a, b;
          if (!eglInitialize(d, &a, &b)) continue;
          const char* vendor = eglQueryString(d, EGL_VENDOR);
          const bool mesa = vendor && std::strstr(vendor, "Mesa");
          if (mesa && want != "device") {
            eglTerminate(d);
            continue;
          }
          ok = try_display(d, "device " + std::to_string(i));
        }
    }
    if (!ok && want != "device" && get_platform && ext.find("EGL_MESA_platform_surfaceless") != std::string::npos)
      ok = try_display(get_platform(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr), "surfaceless");
    if (!ok && want.empty()) ok = try_display(eglGetDisplay(EGL_DEFAULT_DISPLAY), "default display");
    if (!ok)
      throw std::runtime_error("no EGL display gives an OpenGL 3.3 core context (install Mesa's libegl-mesa0 and "
                               "libgl1-mesa-dri for software rendering; SEKIRYU_EGL_PLATFORM=" + want + ")");
    program_ = link();
  }

  static GLuint compile(GLenum type, const char* src) {
    const GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &src, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[1024];
      glGetShaderInfoLog(s, sizeof log, nullptr, log);
      throw std::runtime_error(std::string("shader: ") + log);
    }
    return s;
  }
  static GLuint link() {
    const GLuint p = glCreateProgram();
    glAttachShader(p, compile(GL_VERTEX_SHADER, kVertex));
    glAttachShader(p, compile(GL_FRAGMENT_SHADER, kFragment));
    glLinkProgram(p);
    GLint ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) throw std::runtime_error("shader program does not link");
    return p;
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  std::string name_, error_;
  GLuint program_ = 0;
};

std::mutex g_mutex;  // one context, current on the thread that made it: draw calls serialise

}  // namespace

std::string device_name() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return Context::get().name();
}

std::vector<uint8_t> draw(const DrawCall& call) {
  std::lock_guard<std::mutex> lock(g_mutex);
  Context& ctx = Context::get();
  ctx.make_current();
  GLuint fbo = 0, rb[2] = {0, 0};
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glGenRenderbuffers(2, rb);
  glBindRenderbuffer(GL_RENDERBUFFER, rb[0]);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, call.width, call.height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb[0]);
  glBindRenderbuffer(GL_RENDERBUFFER, rb[1]);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, call.width, call.height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb[1]);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    glDeleteRenderbuffers(2, rb);
    glDeleteFramebuffers(1, &fbo);
    throw std::runtime_error("off-screen framebuffer of " + std::to_string(call.width) + " x " +
                             std::to_string(call.height) + " is not complete");
  }
  glViewport(0, 0, call.width, call.height);
  glClearColor(call.background[0] / 255.f, call.background[1] / 255.f, call.background[2] / 255.f, 1.f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glViewport(call.viewport[0], call.viewport[1], call.viewport[2], call.viewport[3]);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glUseProgram(ctx.program());
  glUniformMatrix4fv(glGetUniformLocation(ctx.program(), "mvp"), 1, GL_FALSE, call.mvp.data());
  glUniform3fv(glGetUniformLocation(ctx.program(), "light"), 1, call.light.data());
  const GLint floor_loc = glGetUniformLocation(ctx.program(), "shade_floor");
  GLuint vao = 0;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  for (size_t m = 0; m < call.meshes.size(); ++m) {
    const Mesh& mesh = *call.meshes[m];
    if (mesh.index.empty()) continue;
    GLuint buf[4];
    glGenBuffers(4, buf);
    glBindBuffer(GL_ARRAY_BUFFER, buf[0]);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.xyz.size() * sizeof(float)), mesh.xyz.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, buf[1]);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.normal.size() * sizeof(float)), mesh.normal.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(1);
    glBindBuffer(GL_ARRAY_BUFFER, buf[2]);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.rgb.size()), mesh.rgb.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(2, 3, GL_UNSIGNED_BYTE, GL_TRUE, 0, nullptr);
    glEnableVertexAttribArray(2);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buf[3]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.index.size() * sizeof(uint32_t)), mesh.index.data(),
                 GL_STATIC_DRAW);
    glUniform1f(floor_loc, mesh.shade_floor);
    // The terrain sits under the flow at depth ~0 along the flow's edge: push it back.
    if (m == 0) {
      glEnable(GL_POLYGON_OFFSET_FILL);
      glPolygonOffset(1.0f, 4.0f);
    } else {
      glDisable(GL_POLYGON_OFFSET_FILL);
    }
    glDrawElements(GL_TRIANGLES, GLsizei(mesh.index.size()), GL_UNSIGNED_INT, nullptr);
    glDeleteBuffers(4, buf);
  }
  glFinish();
  std::vector<uint8_t> px(size_t(call.width) * call.height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, call.width, call.height, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  const GLenum err = glGetError();
  glDeleteVertexArrays(1, &vao);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteRenderbuffers(2, rb);
  glDeleteFramebuffers(1, &fbo);
  if (err != GL_NO_ERROR) throw std::runtime_error("OpenGL error " + std::to_string(err) + " while drawing");
  // GL rows run bottom-up; images top-down.
  const size_t row = size_t(call.width) * 4;
  std::vector<uint8_t> tmp(row);
  for (int y = 0; y < call.height / 2; ++y) {
    uint8_t* a = &px[size_t(y) * row];
    uint8_t* b = &px[size_t(call.height - 1 - y) * row];
    std::memcpy(tmp.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, tmp.data(), row);
  }
  return px;
}

}  // namespace sekiryu::post::render
