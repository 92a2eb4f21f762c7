#include "render/shader.hpp"

#include <string>
#include <vector>

#include "granular/embedded.hpp"
#include "render/render_error.hpp"

namespace granular {
extern const EmbeddedFile kRenderVertexShaders[];
extern const std::size_t kRenderVertexShaders_count;
extern const EmbeddedFile kRenderFragmentShaders[];
extern const std::size_t kRenderFragmentShaders_count;
}  // namespace granular

namespace granular::render {

namespace {

std::string_view find_source(const EmbeddedFile* files, std::size_t count, std::string_view name, const char* ext) {
  for (std::size_t i = 0; i < count; ++i)
    if (files[i].name == name) return files[i].text;
  throw GraphicsError("no shader shaders/" + std::string(name) + ext + " compiled into the program");
}

GLuint compile(const GlApi& gl, GLenum type, std::string_view source, const std::string& label) {
  const GLuint sh = gl.CreateShader(type);
  const GLchar* text = source.data();
  const GLint length = static_cast<GLint>(source.size());
  gl.ShaderSource(sh, 1, &text, &length);
  gl.CompileShader(sh);
  GLint ok = 0;
  gl.GetShaderiv(sh, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint n = 0;
    gl.GetShaderiv(sh, GL_INFO_LOG_LENGTH, &n);
    std::vector<char> log(static_cast<std::size_t>(n) + 1, '\0');
    gl.GetShaderInfoLog(sh, n, nullptr, log.data());
    gl.DeleteShader(sh);
    throw GraphicsError("shader " + label + " does not compile on " +
                        reinterpret_cast<const char*>(gl.GetString(GL_RENDERER)) + ":\n" + log.data());
  }
  return sh;
}

}  // namespace

GLuint build_program(const GlApi& gl, std::string_view vertex, std::string_view fragment) {
  const std::string vlabel = "shaders/" + std::string(vertex) + ".vert";
  const std::string flabel = "shaders/" + std::string(fragment) + ".frag";
  const GLuint vs = compile(gl, GL_VERTEX_SHADER,
                            find_source(kRenderVertexShaders, kRenderVertexShaders_count, vertex, ".vert"), vlabel);
  GLuint fs = 0;
  try {
    fs = compile(gl, GL_FRAGMENT_SHADER,
                 find_source(kRenderFragmentShaders, kRenderFragmentShaders_count, fragment, ".frag"), flabel);
  } catch (...) {
    gl.DeleteShader(vs);
    throw;
  }
  const GLuint prog = gl.CreateProgram();
  gl.AttachShader(prog, vs);
  gl.AttachShader(prog, fs);
  gl.LinkProgram(prog);
  gl.DeleteShader(vs);
  gl.DeleteShader(fs);
  GLint ok = 0;
  gl.GetProgramiv(prog, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint n = 0;
    gl.GetProgramiv(prog, GL_INFO_LOG_LENGTH, &n);
    std::vector<char> log(static_cast<std::size_t>(n) + 1, '\0');
    gl.GetProgramInfoLog(prog, n, nullptr, log.data());
    gl.DeleteProgram(prog);
    throw GraphicsError("shaders " + vlabel + " + " + flabel + " do not link:\n" + log.data());
  }
  return prog;
}

}  // namespace granular::render
