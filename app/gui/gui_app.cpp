// run_gui: the window, the GL context and ImGui around a GuiApp (app.hpp).
#include "gui/gui_app.hpp"

#define GLFW_INCLUDE_NONE  // GL comes from render/gl_api.hpp (glcorearb)
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "gui/app.hpp"
#include "gui/gui_prefs.hpp"
#include "gui/input.hpp"
#include "render/gl_api.hpp"

namespace granular::gui {
namespace {

std::string g_glfw_error;

}  // namespace

int run_gui(const GuiOptions& options) {
  glfwSetErrorCallback([](int, const char* text) { g_glfw_error = text ? text : ""; });
  if (!glfwInit()) {
    std::fprintf(stderr, "granular: no display (%s)\n", g_glfw_error.c_str());
    return kNoDisplay;
  }
  Preferences prefs = load_preferences();
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  // The remembered size, but never larger than the screen it opens on.
  if (GLFWmonitor* monitor = glfwGetPrimaryMonitor()) {
    int x = 0, y = 0, w = 0, h = 0;
    glfwGetMonitorWorkarea(monitor, &x, &y, &w, &h);
    if (w > 0 && h > 0) prefs.window_width = std::min(prefs.window_width, w), prefs.window_height = std::min(prefs.window_height, h);
  }
  GLFWwindow* window = glfwCreateWindow(prefs.window_width, prefs.window_height, "granular", nullptr, nullptr);
  if (!window) {
    std::fprintf(stderr, "granular: cannot open an OpenGL 3.3 core window (%s)\n", g_glfw_error.c_str());
    glfwTerminate();
    return kNoDisplay;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  int code = 0;
  try {
    const render::GlApi gl = render::load_gl(reinterpret_cast<render::GetProcAddress>(glfwGetProcAddress));
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    static std::string ini;  // ImGui keeps the pointer
    ini = config_dir().empty() ? std::string() : config_dir() + "/imgui.ini";
    ImGui::GetIO().IniFilename = ini.empty() ? nullptr : ini.c_str();
    ImGui::StyleColorsDark();
    // Text and controls follow the monitor's content scale (HiDPI).
    float sx = 1, sy = 1;
    glfwGetWindowContentScale(window, &sx, &sy);
    if (sx > 1.01f) {
      ImGui::GetStyle().ScaleAllSizes(sx);
      ImGui::GetIO().FontGlobalScale = sx;
    }
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    install_input(window);  // after the backend: ours feeds it (input.hpp)
    ImGui_ImplOpenGL3_Init("#version 330 core");
    {
      GuiApp app(window, gl, options, prefs);
      code = app.run();
    }  // the engine thread stops and joins here, before the context goes
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granular: error: %s\n", e.what());
    code = 1;
  }
  glfwDestroyWindow(window);
  glfwTerminate();
  return code;
}

}  // namespace granular::gui
