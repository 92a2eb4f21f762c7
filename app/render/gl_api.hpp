// The OpenGL 3.3 core functions the renderer uses, as one table of function
// pointers loaded through the current context's GetProcAddress.
//
// Design note. libOSMesa and libGL both export the gl* entry points, so an
// executable that linked either (or both: headless and GUI) would leave it to the
// dynamic linker which implementation a call reaches. Nothing here calls gl*
// directly and nothing links libGL: each context's own loader
// (OSMesaGetProcAddress now, glfwGetProcAddress for the GUI) fills a GlApi, and
// every call goes through it. <GL/glcorearb.h> is included only for the types,
// the constants and the PFNGL...PROC typedefs; without GL_GLEXT_PROTOTYPES it
// declares no functions, so a stray direct call does not even compile.
#pragma once

#include <GL/glcorearb.h>

#include <string>

namespace granular::render {

// X(type, name): the function gl<name>.
#define GRANULAR_GL_FUNCTIONS(X)                                        \
  X(PFNGLGETERRORPROC, GetError)                                        \
  X(PFNGLGETINTEGERVPROC, GetIntegerv)                                  \
  X(PFNGLGETSTRINGPROC, GetString)                                      \
  X(PFNGLVIEWPORTPROC, Viewport)                                        \
  X(PFNGLSCISSORPROC, Scissor)                                          \
  X(PFNGLENABLEPROC, Enable)                                            \
  X(PFNGLDISABLEPROC, Disable)                                          \
  X(PFNGLBLENDFUNCSEPARATEPROC, BlendFuncSeparate)                      \
  X(PFNGLCLEARCOLORPROC, ClearColor)                                    \
  X(PFNGLCLEARPROC, Clear)                                              \
  X(PFNGLFINISHPROC, Finish)                                            \
  X(PFNGLPIXELSTOREIPROC, PixelStorei)                                  \
  X(PFNGLREADPIXELSPROC, ReadPixels)                                    \
  X(PFNGLREADBUFFERPROC, ReadBuffer)                                    \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                                    \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                              \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                                    \
  X(PFNGLBUFFERDATAPROC, BufferData)                                    \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                          \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                    \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                          \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)          \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                  \
  X(PFNGLVERTEXATTRIBDIVISORPROC, VertexAttribDivisor)                  \
  X(PFNGLDRAWARRAYSINSTANCEDPROC, DrawArraysInstanced)                  \
  X(PFNGLCREATESHADERPROC, CreateShader)                                \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                                \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                              \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                                  \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                        \
  X(PFNGLDELETESHADERPROC, DeleteShader)                                \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                              \
  X(PFNGLATTACHSHADERPROC, AttachShader)                                \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                                  \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                      \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                              \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                                    \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                    \
  X(PFNGLUNIFORM1IPROC, Uniform1i)                                      \
  X(PFNGLUNIFORM1FPROC, Uniform1f)                                      \
  X(PFNGLUNIFORM2FPROC, Uniform2f)                                      \
  X(PFNGLUNIFORM4FPROC, Uniform4f)                                      \
  X(PFNGLGENTEXTURESPROC, GenTextures)                                  \
  X(PFNGLDELETETEXTURESPROC, DeleteTextures)                            \
  X(PFNGLBINDTEXTUREPROC, BindTexture)                                  \
  X(PFNGLACTIVETEXTUREPROC, ActiveTexture)                              \
  X(PFNGLTEXIMAGE2DPROC, TexImage2D)                                    \
  X(PFNGLTEXPARAMETERIPROC, TexParameteri)                              \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                          \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                    \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                          \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)          \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)            \
  X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                        \
  X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                  \
  X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                        \
  X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)                  \
  X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer)

struct GlApi {
#define GRANULAR_GL_MEMBER(type, name) type name = nullptr;
  GRANULAR_GL_FUNCTIONS(GRANULAR_GL_MEMBER)
#undef GRANULAR_GL_MEMBER

  // What the context says about itself (filled by load()).
  int major = 0, minor = 0;
  std::string version, renderer;
};

// A context's loader: name ("glClear") -> entry point, or null.
using GetProcAddress = void* (*)(const char* name);

// Fills every entry from `get_proc` (the current context's loader) and checks that
// the context is OpenGL 3.3 or newer. Throws GraphicsError naming a missing
// function or the version found.
GlApi load_gl(GetProcAddress get_proc);

// Throws GraphicsError when glGetError reports something; `where` names the step.
void check_gl(const GlApi& gl, const char* where);

}  // namespace granular::render
