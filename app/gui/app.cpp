#include "gui/app.hpp"

#include <fmt/format.h>

#define GLFW_INCLUDE_NONE  // GL comes from render/gl_api.hpp (glcorearb)
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <malloc.h>  // mallinfo2 (glibc): the soak's heap figures

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "granular/atomic_file.hpp"
#include "granular/error.hpp"
#include "granular/presets.hpp"
#include "granular/scene_file.hpp"
#include "granular/spectrum.hpp"
#include "gui/input.hpp"
#include "gui/picking.hpp"
#include "render/periodic.hpp"
#include "render/png_io.hpp"

namespace granular::gui {
namespace {

// The back buffer as llvmpipe keeps it, BGRA with the bottom row first: a
// memcpy (0.2-0.6 ms at 1600 x 900, where GL_RGB took 2-4 ms to convert).
render::BgraPicture read_window_bgra(const render::GlApi& gl, int width, int height) {
  render::BgraPicture p;
  p.width = width, p.height = height;
  p.bgra.resize(static_cast<std::size_t>(width) * height * 4);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadBuffer(GL_BACK);
  gl.ReadPixels(0, 0, width, height, GL_BGRA, GL_UNSIGNED_BYTE, p.bgra.data());
  return p;
}

render::Image read_window(const render::GlApi& gl, int width, int height) {
  return render::to_image(read_window_bgra(gl, width, height));
}

// A scene that is a file is named by its absolute path, so that the preferences
// find it from any folder (#30 item 13: a relative last scene was "no such file"
// from another folder, and the GUI fell back to the seed); a preset by its name.
std::string scene_key(const std::string& name) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(name, ec)) return name;
  const std::filesystem::path abs = std::filesystem::absolute(name, ec);
  return ec ? name : abs.lexically_normal().string();
}

}  // namespace

GuiApp::GuiApp(GLFWwindow* window, const render::GlApi& gl, const GuiOptions& options, Preferences prefs)
    : window_(window), gl_(gl), renderer_(gl), options_(options), prefs_(std::move(prefs)), ensemble_(gl) {
  scene_name_ = options.scene.empty() ? prefs_.last_scene : options.scene;
  try {
    settings_ = load_scene_or_preset(scene_name_, options.overrides);
  } catch (const Error& e) {
    load_error_ = e.what();
    // A scene named on the command line and refused is said where it was typed,
    // not only in the window that opens on the seed instead.
    if (!options.scene.empty()) {
      std::istringstream lines(e.what());
      for (std::string line; std::getline(lines, line);) std::fprintf(stderr, "granular: error: %s\n", line.c_str());
      std::fprintf(stderr, "granular: gui: opening the seed's scene instead\n");
    }
    scene_name_ = "seed";
    settings_ = load_preset("seed");
  }
  scene_name_ = scene_key(scene_name_);
  edit_ = settings_;
  path_ = std::filesystem::exists(scene_name_) ? scene_name_ : "my-scene.toml";
  lesson_on_ = options.lesson;
  if (lesson_on_) backbone_ = true;
  // The Mechanics worker's dense solves (small backbones' modes) share the cores
  // with the engine and the drawing: OpenBLAS's own pool would only contend
  // (spectrum.hpp measured 3.6 s against 0.73 s on 2 busy cores).
  set_dense_solver_threads(1);
  sim_ = std::make_unique<SimulationThread>(settings_, !options.start_paused);
  lesson_pace_ = options.lesson_pace;
  if (lesson_on_) send_lesson();
  if (!options.script.empty()) script_ = read_script(options.script);
  if (!options.ensemble.empty()) open_ensemble(options.ensemble);
  last_frame_ = std::chrono::steady_clock::now();
}

int GuiApp::run() {
  const char* state_path = std::getenv("GRANULAR_GUI_STATE");  // for the X-event tests (tests/gui)
  for (;;) {
    begin_input_frame();
    glfwPollEvents();
    if (window_lost()) break;
    if (glfwWindowShouldClose(window_)) glfwSetWindowShouldClose(window_, GLFW_FALSE), quit_ = true;
    if (quit_ && !finishing_before_quit()) break;
    // The size as it is now, kept for the preferences: a window destroyed from
    // outside has none to read at the end (#30 item 14). Read on a window that
    // has just been destroyed, GLFW returns what XGetWindowAttributes left in its
    // unfilled struct (seen: the size the window opened with, so 1100 x 700 was
    // saved as 1600 x 900 under load); the X error arrives inside that call, so
    // the loss is known right after it.
    {
      int w = 0, h = 0;
      glfwGetWindowSize(window_, &w, &h);
      if (window_lost()) break;
      window_w_ = w, window_h_ = h;
    }
    int fb_w = 0, fb_h = 0;
    glfwGetFramebufferSize(window_, &fb_w, &fb_h);
    if (fb_w <= 0 || fb_h <= 0) {  // minimised: draw nothing, ask for nothing
      glfwWaitEventsTimeout(0.1);
      continue;
    }
    frame();
    if (window_lost()) break;
    glfwSwapBuffers(window_);
    after_swap();
    ++frames_;
    const auto now = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(now - last_frame_).count();
    if (frames_ > 1) frame_times_.add(dt), fps_ = 0.9 * fps_ + 0.1 * (dt > 0 ? 1.0 / dt : 0.0);
    last_frame_ = now;
    if (canvas_redrawn_) {
      canvas_redrawn_ = false;
      ++canvas_frames_;
      last_canvas_ = now;
      // Slow from a 15th of a second on, fast again below a 25th (no flapping).
      const bool slow = dt > (canvas_interval_ > 0 ? 1.0 / 25.0 : 1.0 / 15.0);
      canvas_interval_ = frames_ > 1 && slow ? dt : 0.0;
    }
    if (state_path) write_state(state_path);
  }
  // Closed by Ctrl+Q, the window manager, the script or the window's loss: the
  // same clean end, preferences kept, a recording finished (with no window to
  // say it in, on stderr).
  if (recorder_.recording() || recorder_.encoding())
    if (const std::string m = recorder_.finish(); !m.empty()) std::fprintf(stderr, "granular: gui: %s\n", m.c_str());
  if (window_w_ > 0 && window_h_ > 0) prefs_.window_width = window_w_, prefs_.window_height = window_h_;
  prefs_.last_scene = scene_name_;
  save_preferences(prefs_);
  if (state_path) write_state(state_path);
  return 0;
}

void GuiApp::frame() {
  if (canvas_interval_ <= 0 ||
      std::chrono::duration<double>(std::chrono::steady_clock::now() - last_canvas_).count() >= canvas_interval_)
    sim_->request_frame();
  if (const Frame* f = sim_->acquire()) frame_ = f, follow_selection();
  take_mechanics();
  if (frame_ && lesson_on_) lesson_.update(frame_->status);
  if (auto done = recorder_.poll()) {
    notice(*done);
    if (quit_) std::fprintf(stderr, "granular: gui: %s\n", done->c_str());  // the window goes next
  }
  if (frame_ && frame_->status.saved_serial != saved_serial_) {
    saved_serial_ = frame_->status.saved_serial;
    if (!frame_->status.saved.empty()) notice(frame_->status.saved);
  }

  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  // A window destroyed from outside after the loop's size check reads back a
  // size GLFW took from a failed XGetWindowAttributes (the X error handler has
  // marked it lost by then), which can be negative: ImGui would abort on it. No
  // frame; the loop sees the loss and ends cleanly.
  if (window_lost() || !(ImGui::GetIO().DisplaySize.x >= 0.0f && ImGui::GetIO().DisplaySize.y >= 0.0f)) return;
  ImGui::NewFrame();
  const ImGuiIO& io = ImGui::GetIO();
  float scale_x = 1, scale_y = 1;
  glfwGetWindowContentScale(window_, &scale_x, &scale_y);
  regions_ = layout_regions(io.DisplaySize.x, io.DisplaySize.y, scale_x, ImGui::GetTextLineHeightWithSpacing(),
                            enum_from_name<PlotPlace>(prefs_.plots).value_or(PlotPlace::Auto));
  slider_places().clear();

  widgets_.clear();
  plot_titles_.clear();
  drawn_plots().clear();
  process_keys();
  draw_drawing();
  draw_mode_arrows();
  handle_mouse();
  draw_annotation();
  draw_panel();
  draw_plot_window();
  draw_status_bar();
  {  // every frame: a window closed by its own button frees its textures on the next
    const Rect& d = regions_.drawing;
    const auto r = ensemble_.draw(d.x, d.y, d.w, d.h);
    if (ensemble_.is_open()) widgets_["ensemble_window"] = Rect{r[0], r[1], r[2], r[3]};
  }
  ImGui::Render();
  int fb_w = 0, fb_h = 0;
  glfwGetFramebufferSize(window_, &fb_w, &fb_h);
  gl_.Viewport(0, 0, fb_w, fb_h);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  after_frame();
  run_script();
}

double GuiApp::fb_scale() const {
  int w = 0, h = 0, fw = 0, fh = 0;
  glfwGetWindowSize(window_, &w, &h);
  glfwGetFramebufferSize(window_, &fw, &fh);
  return w > 0 ? static_cast<double>(fw) / w : 1.0;
}

// ---------------------------------------------------------------- the drawing

render::View GuiApp::current_view() const {
  const double k = fb_scale();
  const int w = std::max(1, static_cast<int>(regions_.drawing.w * k));
  const int h = std::max(1, static_cast<int>(regions_.drawing.h * k));
  render::View v = render::make_layout(frame_->snapshot, render_options_, w, h).view;
  if (zoom_ != 1.0 || pan_x_ != 0.0 || pan_y_ != 0.0) {
    // Zoom about the centre of the drawing, then pan (world units).
    const double cx = v.origin_x + 0.5 * w / v.scale, cy = v.origin_y + 0.5 * h / v.scale;
    v.scale *= zoom_;
    v.origin_x = cx - 0.5 * w / v.scale + pan_x_;
    v.origin_y = cy - 0.5 * h / v.scale + pan_y_;
  }
  return v;
}

void GuiApp::open_ensemble(const std::string& dir) {
  ensemble_dir_ = dir;
  const EnsembleView::Opened o = ensemble_.open(dir);
  if (!o.ok) {
    ensemble_error_ = o.message;
    return;
  }
  ensemble_error_.clear();
  notice(o.message.empty() ? fmt::format("opened the ensemble {}: {} size(s), {} plot(s)", dir, ensemble_.rows(),
                                         ensemble_.plots())
                           : o.message);
}

void GuiApp::note(const std::string& name) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  widgets_[name] = Rect{a.x, a.y, b.x - a.x, b.y - a.y};
}

// A selected contact shows its force now; one that has opened is deselected,
// and the message box says so (#30 item 7: it stayed drawn with its old force).
void GuiApp::follow_selection() {
  if (!selected_ || !frame_) return;
  const int i = selected_->i, j = selected_->j;
  selected_ = find_contact(frame_->snapshot, i, j);
  if (!selected_) notice(fmt::format("contact {}-{} has opened: no longer selected", i, j));
}

void GuiApp::fit_view() {
  zoom_ = 1.0, pan_x_ = pan_y_ = 0.0;
  hover_ = -1;
  selected_.reset();
}

void GuiApp::draw_drawing() {
  int fb_w = 0, fb_h = 0;
  glfwGetFramebufferSize(window_, &fb_w, &fb_h);
  gl_.Viewport(0, 0, fb_w, fb_h);
  gl_.ClearColor(0.094f, 0.094f, 0.11f, 1.0f);
  gl_.Clear(GL_COLOR_BUFFER_BIT);
  if (!frame_ || regions_.drawing.w < 2 || regions_.drawing.h < 2) return;
  const double k = fb_scale();
  const int w = static_cast<int>(regions_.drawing.w * k), h = static_cast<int>(regions_.drawing.h * k);
  const int y0 = fb_h - static_cast<int>((regions_.drawing.y + regions_.drawing.h) * k);  // GL's y is up
  render::RenderOptions o = render_options_;
  o.title = frame_->status.settings.name;  // the scene drawn, not one asked for and not yet built
  const bool moving = animate_ && mode_shown();
  o.dim_rattlers = backbone_ || (mode_arrows_ && mode_shown());  // rattlers have no arrows: faint
  o.highlight_grain = hover_;
  try {
    const render::View view = current_view();
    const std::string key =
        fmt::format("{} {} {} {:.17g} {:.17g} {:.17g} {} {} {:.9g} {} {} {} {} {} {}", frame_->serial, w, h,
                    view.origin_x, view.origin_y, view.scale, o.colormap, static_cast<int>(o.force_scale.mode),
                    o.force_scale.value, static_cast<int>(o.color_by), o.dim_rattlers, o.highlight_grain,
                    show_contacts_, show_walls_, o.title) +
        (moving ? fmt::format(" mode {} {:.3f}", mode_, animation_phase()) : std::string());
    // A slow canvas is drawn into the cache (and copied every frame); a fast one
    // straight into the window every frame, which costs less than the copy.
    const bool cached = canvas_interval_ > 0;
    if (cached != static_cast<bool>(canvas_)) {
      canvas_.reset();
      list_key_.clear();  // draw it again, the other way
    }
    if (key != list_key_) {
      Snapshot filtered;
      const Snapshot* s = &frame_->snapshot;
      if (!show_contacts_ || !show_walls_ || moving) {  // a copy only when something is hidden or moves
        if (moving) animate_snapshot(frame_->snapshot, filtered);  // drawing only: the engine's state is untouched
        else filtered = frame_->snapshot;
        if (!show_contacts_) filtered.contacts.clear();
        if (!show_walls_)
          for (int i = filtered.n_free; i < static_cast<int>(filtered.radius.size()); ++i) filtered.radius[i] = 0;
        s = &filtered;
      }
      list_ = renderer_.build(*s, o, w, h, view);
      if (cached) {
        if (!canvas_ || canvas_->width() != w || canvas_->height() != h)
          canvas_ = std::make_unique<render::OffscreenTarget>(gl_, w, h);
        canvas_->bind();
        renderer_.submit(list_, 0, 0);
      }
      list_key_ = key;
      canvas_redrawn_ = true;
    }
    if (cached && canvas_) canvas_->blit_to_default(static_cast<int>(regions_.drawing.x * k), y0);
    else renderer_.submit(list_, static_cast<int>(regions_.drawing.x * k), y0);
    gl_.Viewport(0, 0, fb_w, fb_h);
  } catch (const std::exception& e) {
    render_error_ = e.what();
  }
}

std::optional<std::pair<double, double>> GuiApp::mouse_world() const {
  if (!frame_) return std::nullopt;
  const ImGuiIO& io = ImGui::GetIO();
  if (!regions_.drawing.contains(io.MousePos.x, io.MousePos.y)) return std::nullopt;
  const double k = fb_scale();
  const render::View v = current_view();
  const double px = (io.MousePos.x - regions_.drawing.x) * k;
  const double py = (regions_.drawing.y + regions_.drawing.h - io.MousePos.y) * k;
  return std::make_pair(v.origin_x + px / v.scale, v.origin_y + py / v.scale);
}

// Wheel: zoom about the cursor. Right or middle drag: pan. Hover: a grain's
// numbers. Click: a contact's force. Drag a grain: pull it (the poke).
void GuiApp::handle_mouse() {
  ImGuiIO& io = ImGui::GetIO();
  hover_ = -1;
  const auto at = mouse_world();
  const bool over = at && !io.WantCaptureMouse;
  if (poke_grain_ >= 0) {  // the hold outlives leaving the drawing
    if (frame_) poke_moved_ = displacement(frame_->snapshot, poke_grain_, poke_from_x_, poke_from_y_);
    if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      sim_->post(command::Poke{});
      poke_grain_ = -1;
      poke_dragging_ = false;
    } else if (at) {
      if (!poke_dragging_ && std::hypot(io.MousePos.x - poke_press_x_, io.MousePos.y - poke_press_y_) > poke_drag_px_)
        poke_dragging_ = true;
      if (poke_dragging_)
        sim_->post(command::Poke{Poke{poke_grain_, at->first, at->second, kPokeStiffness, kPokeMaxForce}});
    }
  }
  if (!over) return;
  const double wx = at->first, wy = at->second;
  const double k = fb_scale();
  render::View v = current_view();
  if (io.MouseWheel != 0.0f) {
    zoom_ = std::clamp(zoom_ * std::pow(1.15, io.MouseWheel), 0.2, 200.0);
    // Keep the world point under the cursor where it is.
    if (const auto after = mouse_world()) pan_x_ += wx - after->first, pan_y_ += wy - after->second;
    v = current_view();
  }
  if (ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle)) {
    pan_x_ -= io.MouseDelta.x * k / v.scale;
    pan_y_ += io.MouseDelta.y * k / v.scale;
  }
  const Snapshot& s = frame_->snapshot;
  // Only over the cell: outside it nothing is drawn (the periodic images are
  // inside it), though a periodic distance would still find a grain there.
  const bool in_cell = wx >= 0.0 && wx < s.width && (!s.periodic_y || (wy >= 0.0 && wy < s.height));
  hover_ = in_cell ? pick_grain(s, wx, wy) : -1;
  if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    selected_ = in_cell ? pick_contact(s, wx, wy, 8.0 * k / v.scale) : std::nullopt;  // within 8 pixels
    if (hover_ >= 0 && hover_ < s.n_free) {
      poke_grain_ = hover_;
      poke_dragging_ = false;
      poke_press_x_ = io.MousePos.x, poke_press_y_ = io.MousePos.y;
      // A press on a contact line is a click that selects it: a hand that moves a
      // few pixels while clicking pulls nothing (#30 item 7). A drag still pulls.
      poke_drag_px_ = selected_ ? 12.0f : 3.0f;
      poke_from_x_ = s.x[hover_], poke_from_y_ = s.y[hover_];
      poke_moved_ = 0;
    }
  }
  if (hover_ >= 0 && poke_grain_ < 0) {
    // Beside the pointer, inside the drawing: to its left or above it where the
    // right or bottom edge is near (#30 item 14: ImGui's tooltip spilled onto the
    // panel). Placed from its size in the last frame, which is nearly this one's.
    const Rect& d = regions_.drawing;
    const ImVec2 m = io.MousePos, size = grain_tip_size_;
    const float gap = 16.0f * regions_.scale;
    float x = m.x + gap, y = m.y + gap;
    if (x + size.x > d.x + d.w) x = m.x - gap - size.x;
    if (y + size.y > d.y + d.h) y = m.y - gap - size.y;
    x = std::clamp(x, d.x, std::max(d.x, d.x + d.w - size.x));
    y = std::clamp(y, d.y, std::max(d.y, d.y + d.h - size.y));
    ImGui::SetNextWindowPos({x, y}, ImGuiCond_Always);
    ImGui::SetNextWindowBgAlpha(0.92f);
    ImGui::Begin("##grain", nullptr,
                 ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoInputs |
                     ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav);
    ImGui::Text("grain %d (%s)", hover_,
                s.kind[hover_] == GrainKind::Free ? "free" : s.kind[hover_] == GrainKind::Top ? "top wall" : "bottom wall");
    ImGui::Text("radius %.4f x0", s.radius[hover_]);
    ImGui::Text("contacts %d", s.contact_count[hover_]);
    ImGui::Text("|net contact force| %.4g k_n x0", s.force_sum[hover_]);
    if (hover_ < static_cast<int>(s.rattler.size()))
      ImGui::Text("%s", s.rattler[hover_] ? "rattler (held by nothing)" : "on the rigid backbone");
    if (hover_ < s.n_free) ImGui::TextDisabled("drag to pull it");
    grain_tip_size_ = ImGui::GetWindowSize();
    widgets_["grain_tip"] = Rect{ImGui::GetWindowPos().x, ImGui::GetWindowPos().y, grain_tip_size_.x, grain_tip_size_.y};
    ImGui::End();
  }
}

// The selected contact, the lesson's note at the onset of rigidity, and the pull
// while a grain is held.
void GuiApp::draw_annotation() {
  ImDrawList* dl = ImGui::GetForegroundDrawList();
  const LiveStatus* st = status();
  if (!frame_) return;  // nothing drawn yet
  const render::View v = current_view();
  const double k = fb_scale();
  auto to_screen = [&](double x, double y) {
    const auto p = v.to_pixel(x, y);
    return ImVec2(static_cast<float>(regions_.drawing.x + p[0] / k),
                  static_cast<float>(regions_.drawing.y + regions_.drawing.h - p[1] / k));
  };
  if (selected_) {
    // One line over the contact, outlined so it reads on any colour, at each of
    // its images in the cell (#30 item 14: it was a stack of offset disks).
    const Snapshot& s = frame_->snapshot;
    const SnapshotContact& c = *selected_;
    const Rect& r = regions_.drawing;
    dl->PushClipRect({r.x, r.y}, {r.x + r.w, r.y + r.h}, true);
    render::for_each_image({s.width, s.periodic_y, s.height}, std::min(c.xi, c.xj), std::min(c.yi, c.yj),
                           std::max(c.xi, c.xj), std::max(c.yi, c.yj), [&](double sx, double sy) {
                             const ImVec2 a = to_screen(c.xi + sx, c.yi + sy), b = to_screen(c.xj + sx, c.yj + sy);
                             dl->AddLine(a, b, IM_COL32(20, 24, 40, 255), 7.0f * regions_.scale);
                             dl->AddLine(a, b, IM_COL32(255, 255, 255, 255), 3.0f * regions_.scale);
                           });
    dl->PopClipRect();
  }
  if (st && st->poke.active()) {
    const Snapshot& s = frame_->snapshot;
    const int g = st->poke.grain;
    if (g < static_cast<int>(s.x.size())) {
      const ImVec2 a = to_screen(s.x[g], s.y[g]), b = to_screen(st->poke.x, st->poke.y);
      dl->AddLine(a, b, IM_COL32(255, 255, 255, 220), 2.0f);
      // The force (bounded: the most is named) and what it did: a class reads
      // loose against rigid in the second number, whatever the drag's speed.
      const bool most = st->poke_force >= 0.999 * st->poke.max_force;
      const std::string text = fmt::format("pull {:.2g} k_n x0{}, grain moved {:.3f} x0", st->poke_force,
                                           most ? " (the most)" : "", poke_moved_);
      const ImVec2 size = ImGui::CalcTextSize(text.c_str());
      const Rect& d = regions_.drawing;  // beside the cursor, inside the drawing (not over the panel)
      const ImVec2 at{b.x + 10 + size.x + 4 > d.x + d.w ? std::max(d.x + 4, b.x - 10 - size.x) : b.x + 10,
                      std::clamp(b.y - 10, d.y + 2, std::max(d.y + 2, d.y + d.h - size.y - 2))};
      // On a box of its own: over the contacts and the colour bar it must still read.
      dl->AddRectFilled({at.x - 4, at.y - 2}, {at.x + size.x + 4, at.y + size.y + 2}, IM_COL32(20, 24, 40, 225), 4.0f);
      dl->AddText(at, IM_COL32(255, 255, 255, 255), text.c_str());
    }
  }
  if (!lesson_on_ || lesson_.annotation().empty()) return;
  const Rect& r = regions_.drawing;
  const float wrap = std::min(r.w - 40, 520.0f * regions_.scale);
  const ImVec2 size = ImGui::CalcTextSize(lesson_.annotation().c_str(), nullptr, false, wrap);
  const ImVec2 p0{r.x + 20, r.y + 3.0f * ImGui::GetTextLineHeightWithSpacing()};  // under the title line
  dl->AddRectFilled(p0, {p0.x + size.x + 20, p0.y + size.y + 20}, IM_COL32(20, 24, 40, 235), 6.0f);
  dl->AddRect(p0, {p0.x + size.x + 20, p0.y + size.y + 20}, IM_COL32(240, 200, 60, 255), 6.0f, 0, 2.0f);
  dl->AddText(ImGui::GetFont(), ImGui::GetFontSize(), {p0.x + 10, p0.y + 10}, IM_COL32(255, 240, 200, 255),
              lesson_.annotation().c_str(), nullptr, wrap);
}

// ---------------------------------------------------------------- keys

void GuiApp::process_keys() {
  const bool typing = ImGui::GetIO().WantTextInput;  // a text field has the keys
  for (const KeyPress& k : take_key_presses()) {
    if ((k.mods & GLFW_MOD_CONTROL) && k.key == GLFW_KEY_Q) {
      quit_ = true;  // Ctrl+Q quits even from a text field
      continue;
    }
    if (!typing) press(k.key, k.mods);
  }
}

void GuiApp::press(int key, int mods) {
  if (mods & (GLFW_MOD_CONTROL | GLFW_MOD_ALT | GLFW_MOD_SUPER)) return;
  switch (key) {
    case GLFW_KEY_SPACE: toggle_play(); break;
    case GLFW_KEY_S: single_step(); break;
    case GLFW_KEY_R: reset(settings_); break;
    case GLFW_KEY_P: request_screenshot(); break;
    case GLFW_KEY_E: export_frame(); break;
    case GLFW_KEY_F: fit_view(); break;
    default: break;
  }
}

// ---------------------------------------------------------------- actions

void GuiApp::toggle_play() {
  const LiveStatus* st = status();
  if (st && st->done) {
    notice(st->direction > 0 ? "The sweep is finished (nu_end reached): extend it or decompress (the buttons under "
                               "the messages)."
                             : "The sweep is finished (back at nu_start): compress again (the button under the "
                               "messages).");
    return;
  }
  const bool running = shown_running();
  sim_->post(running ? Command{command::Pause{}} : Command{command::Play{}});
  pending_running_ = !running;
  pending_serial_ = frame_ ? frame_->serial : 0;
}

bool GuiApp::shown_running() const {
  const LiveStatus* st = status();
  // Until a frame made after the press arrives, the press is what the user sees.
  if (pending_running_ && (!frame_ || frame_->serial <= pending_serial_ + 1)) return *pending_running_;
  return st && st->running;
}

void GuiApp::single_step() {
  const LiveStatus* st = status();
  if (st && st->done) {
    notice("The sweep is finished: a step would do nothing; extend it, or decompress or compress again (the buttons "
           "under the messages).");
    return;
  }
  sim_->post(command::SingleStep{});
}

void GuiApp::reset(const Settings& s) {
  settings_ = s;
  edit_ = s;
  lesson_.restart();
  fit_view();
  sim_->post(command::Reset{s});
  sim_->post(command::Play{});
}

// The Scene section's edits: the scene rebuilt, its name marked changed when it
// is no longer the one loaded, and the message saying what it now is (#30 item
// 14: "(2000 grains)" and "teaching" stayed after a reset with 300).
void GuiApp::apply_scene_edits() {
  Settings s = edit_;
  if (const auto problems = s.validate(); !problems.empty()) {
    load_error_ = problems.front();
    return;
  }
  const bool changed = s.grains.count != settings_.grains.count || s.box.width != settings_.box.width ||
                       s.grains.radii.seed != settings_.grains.radii.seed || s.protocol.mode != settings_.protocol.mode ||
                       s.protocol.relaxation != settings_.protocol.relaxation;
  const std::string mark = " (changed)";
  if (changed && !(s.name.size() >= mark.size() && s.name.compare(s.name.size() - mark.size(), mark.size(), mark) == 0))
    s.name += mark;
  load_error_.clear();
  reset(s);
  notice(fmt::format("reset: {}, {} grains, width {:.2f}, seed {}", s.name, s.grains.count, s.box.width,
                     s.grains.radii.seed));
}

void GuiApp::load_named(const std::string& typed) {
  // A relative name not found here is looked for in the output folder, where Save writes.
  std::string name = typed;
  std::error_code ec;
  if (std::filesystem::path(typed).is_relative() && !std::filesystem::exists(typed, ec)) {
    try {
      const std::filesystem::path there = std::filesystem::path(output_folder()) / typed;
      if (std::filesystem::is_regular_file(there, ec)) name = there.string();
    } catch (const std::exception&) {
      // No output folder: the name as typed, refused below if it is nothing.
    }
  }
  try {
    const Settings s = load_scene_or_preset(name, {});
    scene_name_ = scene_key(name);
    reset(s);
    load_error_.clear();
    const bool file = scene_name_ != name || std::filesystem::exists(name, ec);
    notice("loaded " + (file ? scene_name_ : "preset " + name) + " (" + std::to_string(s.grains.count) + " grains)");
  } catch (const Error& e) {
    load_error_ = e.what();
  }
}

void GuiApp::export_frame() {
  try {
    sim_->post(command::SaveFrame{frame_base()});
  } catch (const std::exception& e) {
    notice(e.what());
  }
}

// Saving never loses what was there: the old file is kept as .bak, and the new
// one is written aside and renamed over.
// A relative name goes into the output folder, beside the screenshots (#30 item
// 13: it went to whatever folder the GUI was started from).
void GuiApp::save_scene() {
  std::string path = path_;
  try {
    if (std::filesystem::path(path).is_relative()) path = (std::filesystem::path(output_folder()) / path).string();
  } catch (const std::exception& e) {
    return notice(e.what());
  }
  const Settings s = status() ? status()->settings : settings_;  // live changes included
  std::error_code ec;
  if (std::filesystem::exists(path, ec))
    std::filesystem::copy_file(path, path + ".bak", std::filesystem::copy_options::overwrite_existing, ec);
  try {
    write_file_atomically(path, scene_to_toml(s), "choose a folder you can write to");
  } catch (const Error& e) {
    return notice(e.what());
  }
  path_ = std::filesystem::absolute(path).lexically_normal().string();
  notice("saved " + path_ + " (the previous file, if any, kept as .bak)");
}

void GuiApp::toggle_recording() {
  try {
    int fb_w = 0, fb_h = 0;
    glfwGetFramebufferSize(window_, &fb_w, &fb_h);
    if (recorder_.recording()) {
      notice(recorder_.stop());
    } else {
      // Record again before the last video is whole: it is finished first (its
      // last few pictures, a moment), and both messages are shown.
      const std::string last = recorder_.encoding() ? recorder_.finish() : "";
      notice((last.empty() ? "" : last + "; ") + "recording to " + recorder_.start(fb_w, fb_h));
    }
  } catch (const std::exception& e) {
    notice(e.what());
  }
}

// A quit while recording (Ctrl+Q, the window's close button, a script) first
// finishes the video, the window saying so, then quits (#30 item 6: it exited
// 0 with no MP4 and no word). True while that goes on.
bool GuiApp::finishing_before_quit() {
  if (recorder_.recording()) {
    notice(recorder_.stop() + " Quitting once the video is whole.");
    quit_asked_ = std::chrono::steady_clock::now();
  }
  if (!recorder_.encoding()) return false;
  if (std::chrono::steady_clock::now() - quit_asked_ > std::chrono::seconds(60)) {
    std::fprintf(stderr, "granular: gui: the video was not finished after 60 s; quitting without waiting for it\n");
    return false;
  }
  return true;
}

void GuiApp::after_frame() {
  int fb_w = 0, fb_h = 0;
  glfwGetFramebufferSize(window_, &fb_w, &fb_h);
  if (screenshot_wanted_ || !script_screenshot_.empty()) {
    try {
      const render::Image img = read_window(gl_, fb_w, fb_h);
      if (!script_screenshot_.empty()) {
        render::write_png(script_screenshot_, img);
        script_screenshot_.clear();
      }
      if (screenshot_wanted_) notice("screenshot " + save_screenshot(img));
    } catch (const std::exception& e) {
      notice(e.what());
    }
    screenshot_wanted_ = false;
  }
  // Only when the wall clock has come to the next video frame (Recorder): a
  // window faster than the video reads back no picture it would not use.
  if (recorder_.due()) {
    try {
      recorder_.add(read_window_bgra(gl_, fb_w, fb_h));
    } catch (const std::exception& e) {
      notice(e.what());
      recorder_.stop();
    }
  }
}

// ---------------------------------------------------------------- scripts and state (tests)

void GuiApp::run_script() {
  using Clock = std::chrono::steady_clock;
  while (next_action_ < script_.size()) {
    const ScriptAction& a = script_[next_action_];
    if (a.verb == "wait" || a.verb == "frames") {
      if (!waiting_) {
        waiting_ = true;
        wait_until_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>(a.verb == "wait" ? a.number : 0));
        wait_frames_ = frames_ + static_cast<long long>(a.verb == "frames" ? a.number : 0);
      }
      if (Clock::now() < wait_until_ || frames_ < wait_frames_) return;
      waiting_ = false;
    } else if (a.verb == "until_nu") {
      if (!frame_ || (frame_->status.nu < a.number && !frame_->status.done)) return;
    } else if (a.verb == "fps") {
      if (frame_times_.count() > 0) {
        const double median = frame_times_.median();
        const double seconds = frame_times_.total_seconds();
        try {
          write_file_atomically(
              a.name,
              fmt::format("grains,frames,median_frame_ms,fps,canvas_per_second,engine_steps_per_second\n{},{},{:.3f},"
                          "{:.2f},{:.2f},{:.4g}\n",
                          frame_ ? frame_->snapshot.x.size() : 0, static_cast<unsigned long long>(frame_times_.count()),
                          1e3 * median, 1.0 / median,
                          seconds > 0 ? static_cast<double>(canvas_frames_ - canvas_frames_timed_) / seconds : 0.0,
                          frame_ ? frame_->status.steps_per_second : 0.0),
              "give the script's fps a path in a folder you can write to");
        } catch (const Error& e) {
          notice(e.what());
        }
      }
      frame_times_ = FrameTimes{};  // the next fps is of the frames after this one
      canvas_frames_timed_ = canvas_frames_;
    } else if (a.verb == "record") {
      toggle_recording();
    } else if (a.verb == "key") {
      const int key = a.name == "space" ? GLFW_KEY_SPACE : a.name.size() == 1 ? GLFW_KEY_A + (a.name[0] - 'a') : 0;
      press(key, 0);
    } else if (a.verb == "set") {
      if (a.name == "speed") sim_->post(command::SetSpeed{a.number});
      else sim_->post(command::SetParameter{a.name, a.number});
    } else if (a.verb == "screenshot") {
      script_screenshot_ = a.name;
      ++next_action_;
      return;  // taken after the next frame is drawn
    } else if (a.verb == "quit") {
      quit_ = true;
    }
    ++next_action_;
  }
}

// What a test reads back after sending X events: the GUI's state as JSON,
// written aside and renamed, so a reader never sees half of it.
void GuiApp::write_state(const std::string& path) const {
  nlohmann::json j;
  int ww = 0, wh = 0;
  if (!window_lost()) glfwGetWindowSize(window_, &ww, &wh);
  j["window"] = {ww, wh};
  auto rect = [](const Rect& r) { return nlohmann::json::array({r.x, r.y, r.w, r.h}); };
  j["regions"] = {{"drawing", rect(regions_.drawing)}, {"panel", rect(regions_.panel)}, {"status", rect(regions_.status)},
                  {"plots", rect(regions_.plots)}};
  j["plots_at"] = to_string(regions_.plots_at);
  j["compact"] = regions_.compact;
  j["plot_window_scroll"] = plot_window_scroll_;
  {
    nlohmann::json places = nlohmann::json::object();
    for (const auto& [label, p] : slider_places())
      places[label] = {{"frame", {p.frame[0], p.frame[1], p.frame[2], p.frame[3]}},
                       {"grab", {p.grab[0], p.grab[1], p.grab[2], p.grab[3]}},
                       {"text", {p.text[0], p.text[1], p.text[2], p.text[3]}}, {"shown", p.shown}};
    j["sliders"] = places;
  }
  j["frames"] = frames_;
  j["fps"] = fps_;
  j["canvas_frames"] = canvas_frames_;
  // The heap in use (every malloc arena), beside the resident size the soak
  // reads from /proc: a leak grows this; fragmentation grows only the other.
  const struct mallinfo2 heap = mallinfo2();
  j["heap_mib"] = static_cast<double>(heap.uordblks) / (1024.0 * 1024.0);
  j["heap_held_mib"] = static_cast<double>(heap.arena + heap.hblkhd) / (1024.0 * 1024.0);  // taken from the system
  j["scene"] = scene_name_;
  if (frame_) j["title"] = frame_->status.settings.name, j["drawn_grains"] = frame_->snapshot.n_free;
  j["zoom"] = zoom_;
  j["pan"] = {pan_x_, pan_y_};
  j["hover"] = hover_;
  // A text field has the keyboard (a ctrl+clicked slider turned into an input box):
  // what a person waits to see before typing.
  j["text_input"] = ImGui::GetCurrentContext() != nullptr && ImGui::GetIO().WantTextInput;
  j["selected"] = selected_ ? nlohmann::json::array({selected_->i, selected_->j}) : nlohmann::json();
  j["notice"] = notice_;
  j["load_error"] = load_error_;
  j["render_error"] = render_error_;
  j["ensemble"] = {{"open", ensemble_.is_open()}, {"dir", ensemble_.dir()}, {"plots", ensemble_.plots()},
                   {"rows", ensemble_.rows()}, {"error", ensemble_error_},
                   {"scroll_max_y", ensemble_.scroll_max_y()}};
  j["lesson"] = lesson_on_ ? lesson_.chapter().number : 0;
  j["annotation"] = lesson_.annotation();
  j["lesson_now"] = lesson_on_ ? lesson_.chapter().now : std::string();
  j["lesson_text"] = lesson_on_ ? std::string(lesson_.chapter().text) : std::string();
  j["lesson_pace"] = lesson_pace_;
  j["lesson_pace_text"] = lesson_on_ ? lesson_pace_text_ : std::string();
  j["recording"] = recorder_.recording();
  nlohmann::json w;
  for (const auto& [name, r] : widgets_) w[name] = rect(r);
  j["widgets"] = w;
  j["plots"] = plot_titles_;
  j["panel_scroll_max"] = panel_scroll_max_;
  nlohmann::json boxes;
  for (const auto& [id, p] : drawn_plots()) {
    auto labels = [](const auto& list) {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& [text, b] : list) a.push_back({{"text", text}, {"box", {b[0], b[1], b[2], b[3]}}});
      return a;
    };
    nlohmann::json series = nlohmann::json::array();
    for (const DrawnPlot::Shown& q : p.series)
      series.push_back({{"label", q.label}, {"hollow", q.hollow}, {"points", q.points},
                        {"rgba", {q.colour & 0xFF, (q.colour >> 8) & 0xFF, (q.colour >> 16) & 0xFF, q.colour >> 24}}});
    boxes[id] = {{"area", {p.area[0], p.area[1], p.area[2], p.area[3]}}, {"x_labels", labels(p.x_labels)},
                 {"y_labels", labels(p.y_labels)}, {"marker_labels", labels(p.marker_labels)}, {"series", series}};
  }
  j["plot_boxes"] = boxes;
  j["markers"] = markers_shown_;
  j["status_items"] = status_items_;
  if (frame_) j["time"] = frame_->snapshot.time;
  const render::View v = frame_ ? current_view() : render::View{};
  j["view"] = {{"origin", {v.origin_x, v.origin_y}}, {"scale", v.scale}, {"fb_scale", fb_scale()}};
  if (frame_) j["cell"] = {frame_->snapshot.width, frame_->snapshot.periodic_y ? frame_->snapshot.height : 0.0,
                           frame_->snapshot.y_bottom, frame_->snapshot.y_top};
  if (const LiveStatus* st = status()) {
    j["running"] = st->running;          // the engine's own word
    j["shown_running"] = shown_running();  // what the Play/Pause button says
    j["results_columns"] = results_columns_;
    j["results_scroll"] = {results_scroll_[0], results_scroll_[1]};
    j["done"] = st->done;
    j["message"] = st->message;
    j["steps"] = st->steps;
    j["nu"] = st->nu;
    j["rows"] = st->rows.size();
    j["direction"] = st->direction;
    j["grains"] = st->settings.grains.count;
    j["poke_force"] = st->poke_force;
    j["poke_max_force"] = st->poke.active() ? st->poke.max_force : 0.0;
    j["poke_moved"] = poke_grain_ >= 0 ? poke_moved_ : 0.0;
    j["phase"] = st->phase;
    j["pulling"] = st->pulling;
    j["steps_per_second"] = st->steps_per_second;
    j["real_time_factor"] = st->real_time_factor;
    j["target_real_time_factor"] = st->target_real_time_factor;
    j["pace_hold_left"] = st->pace_hold_left;
    j["paused_at_rigidity"] = st->paused_at_rigidity;
    auto num = [](double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); };
    j["edge"] = {{"finding", st->edge.finding}, {"shown", st->edge.shown}, {"nu", num(st->edge.nu)},
                 {"nu_rigid", num(st->edge.nu_rigid)}, {"excess", num(st->edge.at.isostatic_excess)},
                 {"z_rf", st->edge.at.z_rattler_free}, {"result", st->edge.result}};
    if (!st->rows.empty()) {
      const Measurement& m = st->rows.back();
      j["last_row"] = {{"nu", m.nu}, {"z", m.z}, {"z_rf", m.z_rattler_free}, {"excess", num(m.isostatic_excess)},
                       {"rattlers", m.rattlers}, {"direction", m.direction}, {"at_rest", m.at_rest}};
    }
    j["nu_j"] = std::isnan(st->jam.nu_j) ? nlohmann::json() : nlohmann::json(st->jam.nu_j);
    j["jam_running"] = st->jam.running;
    j["jam_trials"] = st->jam.trials;
    j["jam_result"] = st->jam.result;
    nlohmann::json p;
    nlohmann::json ranges;
    for (const LiveValue& v : st->parameters) p[v.parameter->key] = v.value, ranges[v.parameter->key] = {v.lo, v.hi};
    j["parameters"] = p;
    j["ranges"] = ranges;  // what each control offers now
    j["force_scale"] = render_options_.force_scale.value;
    j["color_by"] = render::to_string(render_options_.color_by);
    // The drawing's colour bars in screen pixels (the draw list's are GL's, y up, in framebuffer pixels).
    auto bar = [&](const render::PixelRect& b) {
      const double k = fb_scale();
      const Rect& d = regions_.drawing;
      return nlohmann::json::array({d.x + b.x0 / k, d.y + d.h - b.y1 / k, b.width() / k, b.height() / k});
    };
    j["colour_bars"] = {{"contacts", bar(list_.layout.colour_bar)}, {"grains", bar(list_.layout.grain_bar)}};
    j["speed"] = speed_;
    // The Mechanics section as shown (NaN becomes null).
    const MechanicsStatus& ms = st->mechanics;
    nlohmann::json mj = {{"on", ms.on}, {"open", mechanics_open_}, {"measuring", ms.measuring},
                         {"waiting", ms.waiting}, {"refused", ms.refused}, {"mode", mode_},
                         {"arrows_on", mode_arrows_}, {"animate", animate_}, {"arrows", arrows_drawn_},
                         {"arrow_max_px", arrow_max_px_},
                         {"phase", animate_ && mode_shown() ? animation_phase() : 0.0}};
    if (const LiveMechanics* m = mechanics()) {
      const Mechanics& me = m->mechanics;
      const ElasticModuli& e = me.moduli;
      mj.update({{"has", true}, {"ok", m->ok}, {"error", m->error}, {"stale", mechanics_stale()},
                 {"serial", m->of.serial}, {"step", m->of.step}, {"nu", m->of.nu}, {"row", m->of.row},
                 {"seconds", m->seconds}, {"periodic", e.periodic}, {"grains", e.grains}, {"backbone", e.backbone},
                 {"B", e.bulk}, {"G_simple", e.shear_simple}, {"G_pure", e.shear_pure},
                 {"wall_normal", e.wall_normal_stiffness}, {"wall_shear", e.wall_shear_stiffness},
                 {"lowest_eigenvalue", me.lowest_eigenvalue}, {"negative_modes", me.negative_modes},
                 {"note", me.note}, {"eigenvalues", me.modes.eigenvalues}, {"participation", me.modes.participation},
                 {"mode_shown", mode_shown()}});
    } else {
      mj["has"] = false;
    }
    nlohmann::json shown = nlohmann::json::array();
    for (const MechanicsShown& q : mechanics_latencies_)
      shown.push_back({{"nu", q.nu}, {"latency", q.latency}, {"seconds", q.seconds}, {"queued", q.queued},
                       {"delivered", q.delivered}, {"backbone", q.backbone}});
    mj["latencies"] = shown;
    nlohmann::json history = nlohmann::json::array();
    for (const MechanicsPoint& q : ms.history)
      history.push_back({{"nu", q.nu}, {"direction", q.direction}, {"backbone", q.backbone}, {"B", q.bulk},
                         {"G_simple", q.shear_simple}, {"G_pure", q.shear_pure}, {"wall_normal", q.wall_normal},
                         {"wall_shear", q.wall_shear}, {"lowest_eigenvalue", q.lowest_eigenvalue},
                         {"participation", q.participation}});
    mj["history"] = history;
    j["mechanics"] = mj;
  }
  try {
    write_file_atomically(path, j.dump(1) + "\n", "give GRANULAR_GUI_STATE a path in a folder you can write to", "",
                          Fsync::No);  // every frame
  } catch (const Error& e) {
    static bool said = false;  // once, not every frame; the test reading it waits and says so
    if (!std::exchange(said, true)) std::fprintf(stderr, "granular: %s\n", e.what());
  }
}

}  // namespace granular::gui
