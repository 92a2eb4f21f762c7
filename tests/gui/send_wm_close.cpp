/* The window manager's close request, without a window manager: a ClientMessage
   WM_PROTOCOLS / WM_DELETE_WINDOW to a window, as a WM sends it when the user
   clicks the title bar's close button (tests/gui/gui_x11_test.py).
     send_wm_close WINDOW_ID */
#include <X11/Xlib.h>
#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: send_wm_close WINDOW_ID\n");
    return 2;
  }
  Display* d = XOpenDisplay(NULL);
  if (!d) {
    fprintf(stderr, "send_wm_close: no display\n");
    return 1;
  }
  const Window w = (Window)strtoul(argv[1], NULL, 0);
  XEvent e{};
  e.xclient.type = ClientMessage;
  e.xclient.window = w;
  e.xclient.message_type = XInternAtom(d, "WM_PROTOCOLS", False);
  e.xclient.format = 32;
  e.xclient.data.l[0] = (long)XInternAtom(d, "WM_DELETE_WINDOW", False);
  e.xclient.data.l[1] = CurrentTime;
  XSendEvent(d, w, False, NoEventMask, &e);
  XFlush(d);
  XCloseDisplay(d);
  return 0;
}
