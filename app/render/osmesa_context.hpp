// A headless OpenGL 3.3 core context from OSMesa (Mesa's llvmpipe on the CPU).
//
// libOSMesa is opened at run time with dlopen, so a machine without it gets a
// message that says what to install instead of a loader failure before main().
// GRANULAR_OSMESA_LIBRARY overrides the library's name (tests use it to check
// that message).
#pragma once

#include "render/gl_api.hpp"

namespace granular::render {

class OsMesaContext {
 public:
  // Opens libOSMesa, creates a core 3.3 (or newer) context and makes it current.
  // Throws GraphicsError.
  OsMesaContext();
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  const GlApi& gl() const { return gl_; }
  // A context is current in one thread at a time: release() in the thread that
  // made it, make_current() in the next (the ensemble prepares its plots' context
  // on an idle worker and draws on the main thread). Throw GraphicsError.
  void make_current();
  void release();
  const char* library() const { return library_name_; }

 private:
  void* library_ = nullptr;
  void* context_ = nullptr;
  void (*destroy_)(void*) = nullptr;
  unsigned char (*make_current_)(void*, void*, unsigned, int, int) = nullptr;
  const char* library_name_ = nullptr;
  unsigned char buffer_[4 * 4 * 4] = {};  // the context's own surface; we draw into FBOs
  GlApi gl_;
};

}  // namespace granular::render
