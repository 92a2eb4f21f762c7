#include "render/gl_api.hpp"

#include <fmt/format.h>


#include "render/render_error.hpp"

namespace granular::render {

GlApi load_gl(GetProcAddress get_proc) {
  GlApi gl;
#define GRANULAR_GL_LOAD(type, name)                                                        \
  gl.name = reinterpret_cast<type>(get_proc("gl" #name));                                   \
  if (!gl.name)                                                                             \
    throw GraphicsError("the OpenGL context does not provide gl" #name                      \
                        ", which OpenGL 3.3 core has: the driver is too old or not a core " \
                        "profile context");
  GRANULAR_GL_FUNCTIONS(GRANULAR_GL_LOAD)
#undef GRANULAR_GL_LOAD
  // GL_MAJOR_VERSION exists from 3.0 on; an older context leaves the values at 0.
  gl.GetIntegerv(GL_MAJOR_VERSION, &gl.major);
  gl.GetIntegerv(GL_MINOR_VERSION, &gl.minor);
  gl.GetError();  // GL_INVALID_ENUM from a pre-3.0 context; the check below speaks
  auto str = [&](GLenum e) {
    const GLubyte* s = gl.GetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("(unknown)");
  };
  gl.version = str(GL_VERSION);
  gl.renderer = str(GL_RENDERER);
  if (gl.major < 3 || (gl.major == 3 && gl.minor < 3))
    throw GraphicsError("the OpenGL context is version " + gl.version + " (" + gl.renderer +
                        "); the renderer needs OpenGL 3.3 core or newer. Update Mesa (Debian: "
                        "apt-get install libosmesa6) or the graphics driver.");
  return gl;
}

void check_gl(const GlApi& gl, const char* where) {
  const GLenum e = gl.GetError();
  if (e == GL_NO_ERROR) return;
  throw GraphicsError(fmt::format("OpenGL error 0x{:04x} during {}", static_cast<unsigned>(e), where));
}

}  // namespace granular::render
