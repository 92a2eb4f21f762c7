#include "render/osmesa_context.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <string>

#include "render/render_error.hpp"

namespace granular::render {

namespace {

// From <GL/osmesa.h>, which is not included: it pulls in <GL/gl.h> and its gl*
// prototypes, and everything here is reached through dlsym anyway.
constexpr int kOsMesaFormat = 0x22, kOsMesaRgba = 0x1908 /* GL_RGBA */;
constexpr int kOsMesaDepthBits = 0x30, kOsMesaStencilBits = 0x31, kOsMesaAccumBits = 0x32;
constexpr int kOsMesaProfile = 0x33, kOsMesaCoreProfile = 0x34;
constexpr int kOsMesaMajor = 0x36, kOsMesaMinor = 0x37;

using CreateContextAttribs = void* (*)(const int* attribs, void* share);
using MakeCurrent = unsigned char (*)(void* ctx, void* buffer, unsigned type, int width, int height);
using DestroyContext = void (*)(void* ctx);
using OsMesaGetProc = void* (*)(const char* name);

OsMesaGetProc g_get_proc = nullptr;  // set once per process, before load_gl reads it
void* get_proc_trampoline(const char* name) { return g_get_proc(name); }

}  // namespace

// Mesa 22's OSMesa keeps each surface made by OSMesaMakeCurrent for the life of
// the process (a few hundred bytes); LeakSanitizer (the debug preset) is told
// that this one is not ours. The hook is only read when LSan is linked in.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

OsMesaContext::OsMesaContext() {
  const char* env = std::getenv("GRANULAR_OSMESA_LIBRARY");
  library_name_ = env && *env ? env : "libOSMesa.so.8";
  library_ = dlopen(library_name_, RTLD_NOW | RTLD_LOCAL);
  if (!library_) {
    const char* why = dlerror();
    throw GraphicsError(std::string("cannot load ") + library_name_ + " (" + (why ? why : "unknown reason") +
                        "): headless rendering needs Mesa's off-screen OpenGL. Install it "
                        "(Debian/Ubuntu: apt-get install libosmesa6) or point "
                        "GRANULAR_OSMESA_LIBRARY at the library.");
  }
  auto sym = [&](const char* name) {
    void* p = dlsym(library_, name);
    if (!p)
      throw GraphicsError(std::string(library_name_) + " has no " + name +
                          ": it is not OSMesa, or one older than Mesa 12 (install libosmesa6)");
    return p;
  };
  auto create = reinterpret_cast<CreateContextAttribs>(sym("OSMesaCreateContextAttribs"));
  auto make_current = reinterpret_cast<MakeCurrent>(sym("OSMesaMakeCurrent"));
  make_current_ = make_current;
  destroy_ = reinterpret_cast<DestroyContext>(sym("OSMesaDestroyContext"));
  g_get_proc = reinterpret_cast<OsMesaGetProc>(sym("OSMesaGetProcAddress"));

  const int attribs[] = {kOsMesaFormat,    kOsMesaRgba,        kOsMesaDepthBits, 0,
                         kOsMesaStencilBits, 0,                kOsMesaAccumBits, 0,
                         kOsMesaProfile,   kOsMesaCoreProfile, kOsMesaMajor,     3,
                         kOsMesaMinor,     3,                  0};
  context_ = create(attribs, nullptr);
  if (!context_) {
    throw GraphicsError(std::string(library_name_) +
                        " could not create an OpenGL 3.3 core profile context; the renderer needs "
                        "OpenGL 3.3 core or newer (Mesa 12 or newer; Debian: apt-get install libosmesa6). "
                        "Check that MESA_GL_VERSION_OVERRIDE is not set to an older version.");
  }
  // The context's own surface is a few pixels: every picture goes into an FBO of
  // its own size (offscreen.hpp), whose limits GL can be asked about.
  if (!make_current(context_, buffer_, 0x1401 /* GL_UNSIGNED_BYTE */, 4, 4)) {
    destroy_(context_);
    throw GraphicsError(std::string("OSMesaMakeCurrent failed in ") + library_name_);
  }
  try {
    gl_ = load_gl(&get_proc_trampoline);
  } catch (...) {
    make_current_(nullptr, nullptr, 0, 0, 0);
    destroy_(context_);
    context_ = nullptr;
    throw;
  }
}

void OsMesaContext::make_current() {
  if (!make_current_(context_, buffer_, 0x1401 /* GL_UNSIGNED_BYTE */, 4, 4))
    throw GraphicsError(std::string("OSMesaMakeCurrent failed in ") + library_name_);
}

void OsMesaContext::release() { make_current_(nullptr, nullptr, 0, 0, 0); }

OsMesaContext::~OsMesaContext() {
  if (!context_) return;
  // Unbind first, so that no destroyed context stays current.
  make_current_(nullptr, nullptr, 0, 0, 0);
  destroy_(context_);
  // The library stays loaded, here and on every failure above: llvmpipe's
  // threads and atexit handlers outlive a dlclose badly, and LeakSanitizer's
  // suppression names the library, which must still be mapped at exit.
}

}  // namespace granular::render
