// The X error handler of input.hpp, alone with Xlib's header.
#include <X11/Xlib.h>

#include <atomic>

namespace granular::gui {
namespace {

std::atomic<bool> g_lost{false};
int (*g_previous)(Display*, XErrorEvent*) = nullptr;

int on_x_error(Display* display, XErrorEvent* e) {
  // The window went away under us: every later call on it fails with BadWindow,
  // BadDrawable or a GLX error (codes from 128 up). Say "close" and let the loop save.
  if (e->error_code == BadWindow || e->error_code == BadDrawable || e->error_code >= 128) {
    g_lost = true;
    return 0;
  }
  return g_previous ? g_previous(display, e) : 0;
}

}  // namespace

void install_x_error_handler() { g_previous = XSetErrorHandler(on_x_error); }  // GLFW 3.3 on Debian is X11 only

bool window_lost() { return g_lost; }

}  // namespace granular::gui
