// Keys as events, not polled state: a tap shorter than a frame (a teacher's brisk
// press, xdotool's 12 ms) is a press all the same. GLFW's key callback queues
// every press; the frame takes them. Also the X error handler that turns a window
// destroyed from outside (XDestroyWindow, `xdotool windowclose`) into a close
// request instead of Xlib's default: exit(1) with nothing saved.
#pragma once

#include <deque>

struct GLFWwindow;

namespace granular::gui {

struct KeyPress {
  int key = 0;   // GLFW_KEY_*
  int mods = 0;  // GLFW_MOD_*
};

// Installs the key callback on `window`; call after ImGui's GLFW backend is set
// up: the callback feeds the backend itself, holding back for one frame the
// release of a key pressed in the same frame, so ImGui's widgets (Enter, Ctrl+A,
// Backspace in a text field) see brisk taps too.
void install_input(GLFWwindow* window);
// Before each frame's glfwPollEvents: delivers the releases held back.
void begin_input_frame();
// The presses since the last call, in order.
std::deque<KeyPress> take_key_presses();
// True once the window was destroyed from outside (x11_errors.cpp, a file of its
// own: Xlib's macros, KeyPress among them, must not meet the rest).
bool window_lost();
void install_x_error_handler();

}  // namespace granular::gui
