#include "gui/input.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui_impl_glfw.h>

#include <vector>

namespace granular::gui {
namespace {

// All GLFW callbacks run on the main thread, inside glfwPollEvents.
std::deque<KeyPress> g_presses;
bool g_pressed_this_frame = false;  // some key went down in this frame's events
struct Release {
  GLFWwindow* window;
  int key, scancode, mods;
};
std::vector<Release> g_deferred;

void on_key(GLFWwindow* window, int key, int scancode, int action, int mods) {
  if (action == GLFW_PRESS) {
    g_presses.push_back({key, mods});
    g_pressed_this_frame = true;
  } else if (action == GLFW_RELEASE && (g_pressed_this_frame || !g_deferred.empty())) {
    // ImGui 1.86 reads keys as state once a frame: a press and release between
    // two frames would never be seen down. While any key went down this frame,
    // hold every release for one frame, in order: a tap is seen down, and a
    // chord stays a chord (xdotool's Ctrl+A can release Ctrl before A, and Ctrl
    // may have gone down a frame earlier).
    g_deferred.push_back({window, key, scancode, mods});
    return;
  }
  ImGui_ImplGlfw_KeyCallback(window, key, scancode, action, mods);
}

}  // namespace

void install_input(GLFWwindow* window) {
  glfwSetKeyCallback(window, on_key);  // in place of the backend's, which on_key calls
  install_x_error_handler();
}

void begin_input_frame() {
  std::vector<Release> due;
  due.swap(g_deferred);
  g_pressed_this_frame = false;
  for (const Release& r : due) ImGui_ImplGlfw_KeyCallback(r.window, r.key, r.scancode, GLFW_RELEASE, r.mods);
}

std::deque<KeyPress> take_key_presses() {
  std::deque<KeyPress> out;
  out.swap(g_presses);
  return out;
}

}  // namespace granular::gui
