// Design note. The main thread owns the window, ImGui and the renderer; the
// engine runs on a SimulationThread. Each frame the GUI asks for a frame, takes
// the newest one if there is one (a pointer swap under a lock), and draws it; it
// never touches the engine's state. Every control becomes a Command. Settings
// that need a new experiment (N, W, seed, mode, scene) are edited on a copy and
// sent as a Reset. Errors from the engine arrive in the frame's status and are
// shown in red with the way out; the engine is paused, the GUI keeps running.
#include "gui/gui_app.hpp"

#define GLFW_INCLUDE_NONE  // GL comes from render/gl_api.hpp (glcorearb)
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>

#include "granular/error.hpp"
#include "granular/nu_c.hpp"
#include "granular/presets.hpp"
#include "granular/scene_file.hpp"
#include "granular/simulation_thread.hpp"
#include "gui/gui_prefs.hpp"
#include "gui/gui_script.hpp"
#include "gui/plots.hpp"
#include "render/colormap.hpp"
#include "render/gl_api.hpp"
#include "render/png_io.hpp"
#include "render/render_error.hpp"
#include "render/renderer.hpp"

namespace granular::gui {
namespace {

constexpr float kPanelWidth = 430.0f;
std::string g_glfw_error;

Settings resolve_scene(const std::string& scene, const std::vector<std::string>& overrides) {
  return load_scene_or_preset(scene, overrides);
}

std::string timestamp() {
  char buf[32];
  const std::time_t t = std::time(nullptr);
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&t));
  return buf;
}

// Saving never loses what was there: the old file is kept as .bak, and the new
// one is written aside and renamed over.
std::string save_text_file(const std::string& path, const std::string& text) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) std::filesystem::copy_file(path, path + ".bak", std::filesystem::copy_options::overwrite_existing, ec);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) return "cannot write " + tmp + ": choose a folder you can write to";
  }
  std::filesystem::rename(tmp, path, ec);
  return ec ? "cannot rename " + tmp + " to " + path + ": " + ec.message() : "";
}

render::Image read_window(const render::GlApi& gl, int width, int height) {
  render::Image img;
  img.width = width;
  img.height = height;
  img.rgb.resize(static_cast<std::size_t>(width) * height * 3);
  std::vector<std::uint8_t> rows(img.rgb.size());
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadBuffer(GL_BACK);
  gl.ReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, rows.data());
  for (int y = 0; y < height; ++y)  // GL's first row is the bottom one
    std::copy_n(&rows[static_cast<std::size_t>(height - 1 - y) * width * 3], width * 3, &img.rgb[static_cast<std::size_t>(y) * width * 3]);
  return img;
}

// Log-scale slider over [lo, hi] for a positive value.
bool slider_log(const char* label, double& value, double lo, double hi, const char* format) {
  float v = static_cast<float>(std::log10(std::clamp(value, lo, hi)));
  char shown[64];
  std::snprintf(shown, sizeof shown, format, value);
  const bool changed = ImGui::SliderFloat(label, &v, static_cast<float>(std::log10(lo)), static_cast<float>(std::log10(hi)), shown);
  if (changed) value = std::pow(10.0, static_cast<double>(v));
  return changed;
}

class GuiApp {
 public:
  GuiApp(GLFWwindow* window, const render::GlApi& gl, const GuiOptions& options, Preferences prefs)
      : window_(window), gl_(gl), renderer_(gl), options_(options), prefs_(std::move(prefs)) {
    scene_name_ = options.scene.empty() ? prefs_.last_scene : options.scene;
    try {
      settings_ = resolve_scene(scene_name_, options.overrides);
    } catch (const Error& e) {
      load_error_ = e.what();
      scene_name_ = "seed";
      settings_ = load_preset("seed");
    }
    edit_ = settings_;
    std::snprintf(path_buffer_, sizeof path_buffer_, "%s", std::filesystem::exists(scene_name_) ? scene_name_.c_str() : "my-scene.toml");
    sim_ = std::make_unique<SimulationThread>(settings_, !options.start_paused);
    if (!options.script.empty()) script_ = read_script(options.script);
  }

  int run() {
    while (!glfwWindowShouldClose(window_)) {
      glfwPollEvents();
      sim_->request_frame();
      if (const Frame* f = sim_->acquire()) frame_ = f;
      int fb_w = 0, fb_h = 0;
      glfwGetFramebufferSize(window_, &fb_w, &fb_h);
      if (fb_w <= 0 || fb_h <= 0) {  // minimised: draw nothing, ask for nothing
        glfwWaitEventsTimeout(0.1);
        continue;
      }
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      draw_scene(fb_w, fb_h);
      handle_mouse(fb_w, fb_h);
      draw_panel(fb_h);
      handle_keys();
      ImGui::Render();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      after_frame(fb_w, fb_h);
      run_script();
      glfwSwapBuffers(window_);
      ++frames_;
      const auto now = std::chrono::steady_clock::now();
      if (frames_ > 1) frame_seconds_.push_back(std::chrono::duration<double>(now - last_frame_).count());
      last_frame_ = now;
    }
    glfwGetWindowSize(window_, &prefs_.window_width, &prefs_.window_height);
    prefs_.last_scene = scene_name_;
    save_preferences(prefs_);
    return exit_code_;
  }

 private:
  const Snapshot* snapshot() const { return frame_ ? &frame_->snapshot : nullptr; }

  // What is drawn: the frame's snapshot less what the user hid.
  Snapshot visible_snapshot() const {
    Snapshot s = frame_->snapshot;
    if (!show_contacts_) s.contacts.clear();
    if (!show_walls_ || !show_rattlers_) {
      std::vector<int> keep;
      for (int i = 0; i < static_cast<int>(s.x.size()); ++i) {
        const bool wall = s.kind[i] != GrainKind::Free;
        const bool rattler = !wall && i < static_cast<int>(s.rattler.size()) && s.rattler[i];
        if ((wall && !show_walls_) || (rattler && !show_rattlers_)) continue;
        keep.push_back(i);
      }
      std::vector<int> remap(s.x.size(), -1);
      Snapshot t = s;
      auto pick = [&](auto& dst, const auto& src) {
        dst.clear();
        for (int i : keep) dst.push_back(src[i]);
      };
      pick(t.x, s.x), pick(t.y, s.y), pick(t.radius, s.radius), pick(t.kind, s.kind);
      pick(t.contact_count, s.contact_count), pick(t.force_sum, s.force_sum);
      t.rattler.clear();
      t.n_free = 0;
      for (std::size_t k = 0; k < keep.size(); ++k) {
        remap[keep[k]] = static_cast<int>(k);
        if (keep[k] < static_cast<int>(s.rattler.size())) t.rattler.push_back(s.rattler[keep[k]]);
        if (s.kind[keep[k]] == GrainKind::Free) ++t.n_free;
      }
      t.contacts.clear();
      for (SnapshotContact c : s.contacts)
        if (remap[c.i] >= 0 && remap[c.j] >= 0) c.i = remap[c.i], c.j = remap[c.j], t.contacts.push_back(c);
      s = std::move(t);
    }
    return s;
  }

  render::View current_view(int w, int h) const {
    render::View v = render::make_layout(frame_->snapshot, render_options_, w, h).view;
    if (zoom_ != 1.0 || pan_x_ != 0.0 || pan_y_ != 0.0) {
      // Zoom about the centre of the drawing area, then pan (world units).
      const double cx = v.origin_x + 0.5 * w / v.scale, cy = v.origin_y + 0.5 * h / v.scale;
      v.scale *= zoom_;
      v.origin_x = cx - 0.5 * w / v.scale + pan_x_;
      v.origin_y = cy - 0.5 * h / v.scale + pan_y_;
    }
    return v;
  }

  void draw_scene(int fb_w, int fb_h) {
    scene_w_ = std::max(1, fb_w - static_cast<int>(kPanelWidth * fb_scale()));
    gl_.Viewport(0, 0, fb_w, fb_h);
    gl_.ClearColor(0.094f, 0.094f, 0.11f, 1.0f);
    gl_.Clear(GL_COLOR_BUFFER_BIT);
    if (!frame_) return;
    render_options_.title = settings_.name;
    try {
      // Copy the snapshot only when something is hidden: at 10^5 grains a copy per
      // frame is megabytes.
      std::optional<Snapshot> filtered;
      if (!show_contacts_ || !show_walls_ || !show_rattlers_) filtered = visible_snapshot();
      const Snapshot& s = filtered ? *filtered : frame_->snapshot;
      if (zoom_ != 1.0 || pan_x_ != 0.0 || pan_y_ != 0.0)
        renderer_.draw(s, render_options_, scene_w_, fb_h, current_view(scene_w_, fb_h));
      else
        renderer_.draw(s, render_options_, scene_w_, fb_h);
    } catch (const std::exception& e) {
      render_error_ = e.what();
    }
  }

  double fb_scale() const {
    int w = 0, fw = 0, h = 0;
    glfwGetWindowSize(window_, &w, &h);
    glfwGetFramebufferSize(window_, &fw, &h);
    return w > 0 ? static_cast<double>(fw) / w : 1.0;
  }

  // Pan with the right or middle button, zoom with the wheel, hover a grain for
  // its numbers, click a contact for its force.
  void handle_mouse(int fb_w, int fb_h) {
    (void)fb_w;
    ImGuiIO& io = ImGui::GetIO();
    if (!frame_ || io.WantCaptureMouse) return;
    const double k = fb_scale();
    const double mx = io.MousePos.x * k, my = fb_h - io.MousePos.y * k;
    if (mx < 0 || mx > scene_w_) return;
    render::View v = current_view(scene_w_, fb_h);
    const double wx = v.origin_x + mx / v.scale, wy = v.origin_y + my / v.scale;
    if (io.MouseWheel != 0.0f) {
      const double factor = std::pow(1.15, io.MouseWheel);
      // Keep the world point under the cursor where it is.
      zoom_ = std::clamp(zoom_ * factor, 0.2, 200.0);
      const render::View after = current_view(scene_w_, fb_h);
      pan_x_ += wx - (after.origin_x + mx / after.scale);
      pan_y_ += wy - (after.origin_y + my / after.scale);
    }
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle)) {
      pan_x_ -= io.MouseDelta.x * k / v.scale;
      pan_y_ += io.MouseDelta.y * k / v.scale;
    }
    const Snapshot& s = frame_->snapshot;
    const double W = s.width;
    auto wrapped_dx = [&](double dx) { return dx - W * std::round(dx / W); };
    int hover = -1;
    for (int i = 0; i < static_cast<int>(s.x.size()); ++i) {
      const double dx = wrapped_dx(wx - s.x[i]), dy = wy - s.y[i];
      if (dx * dx + dy * dy < s.radius[i] * s.radius[i]) {
        hover = i;
        break;
      }
    }
    if (hover >= 0) {
      ImGui::BeginTooltip();
      ImGui::Text("grain %d (%s)", hover, s.kind[hover] == GrainKind::Free ? "free" : s.kind[hover] == GrainKind::Top ? "top wall" : "bottom wall");
      ImGui::Text("radius %.4f", s.radius[hover]);
      ImGui::Text("contacts %d", s.contact_count[hover]);
      ImGui::Text("|net contact force| %.4g", s.force_sum[hover]);
      if (hover < static_cast<int>(s.rattler.size())) ImGui::Text("%s", s.rattler[hover] ? "rattler" : "in the rigid backbone");
      ImGui::EndTooltip();
    }
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
      selected_contact_.reset();
      double best = 8.0 * k / v.scale;  // 8 pixels
      for (const SnapshotContact& c : s.contacts) {
        for (double shift : {0.0, -W, W}) {
          const double ax = c.xi + shift, ay = c.yi, bx = c.xj + shift, by = c.yj;
          const double ex = bx - ax, ey = by - ay, len2 = ex * ex + ey * ey;
          const double t = len2 > 0 ? std::clamp(((wx - ax) * ex + (wy - ay) * ey) / len2, 0.0, 1.0) : 0.0;
          const double d = std::hypot(wx - (ax + t * ex), wy - (ay + t * ey));
          if (d < best) best = d, selected_contact_ = c;
        }
      }
    }
  }

  void draw_panel(int fb_h) {
    const float h = static_cast<float>(fb_h / fb_scale());
    ImGui::SetNextWindowPos(ImVec2(ImGui::GetIO().DisplaySize.x - kPanelWidth, 0), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(kPanelWidth, h), ImGuiCond_FirstUseEver);
    ImGui::Begin("granular");
    const LiveStatus* st = frame_ ? &frame_->status : nullptr;

    if (!load_error_.empty()) message_box("Could not load the scene", load_error_, &load_error_);
    if (st && !st->message.empty()) message_box("Paused", st->message, nullptr);
    if (!render_error_.empty()) message_box("Drawing failed", render_error_, &render_error_);
    if (!notice_.empty()) ImGui::TextWrapped("%s", notice_.c_str());

    // Run controls.
    const bool running = st && st->running;
    if (ImGui::Button(running ? "Pause (space)" : "Play (space)")) toggle_play(running);
    ImGui::SameLine();
    if (ImGui::Button("Step (s)")) sim_->post(command::SingleStep{});
    ImGui::SameLine();
    if (ImGui::Button("Reset (r)")) reset(settings_);
    ImGui::SameLine();
    if (ImGui::Button("Screenshot (p)")) screenshot_request_ = "granular-" + timestamp() + ".png";
    if (ImGui::Button(recording_ ? "Stop recording" : "Record")) toggle_recording();
    if (recording_) ImGui::SameLine(), ImGui::Text("%d frames to %s", record_frames_, record_dir_.c_str());

    if (st) {
      ImGui::Separator();
      const Measurement* last = st->rows.empty() ? nullptr : &st->rows.back();
      ImGui::Text("nu %.4f   step %lld   t %.1f", st->nu, st->steps, frame_->snapshot.time);
      ImGui::Text("Z %.3f   Z rattler-free %.3f   p %.3g", frame_->snapshot.z, frame_->snapshot.z_rattler_free, frame_->snapshot.pressure);
      ImGui::Text("mean E_k %.3g (threshold %.1e)", st->mean_kinetic_energy, st->settings.protocol.relaxation_threshold);
      ImGui::Text("%.3g steps/s   real-time factor %.3g (asked %s)", st->steps_per_second, st->real_time_factor,
                  st->target_real_time_factor > 0 ? std::to_string(st->target_real_time_factor).c_str() : "max");
      if (last) ImGui::Text("%zu relaxed states; last at nu %.4f", st->rows.size(), last->nu);
      if (st->done) ImGui::TextColored(ImVec4(0.5f, 0.9f, 0.5f, 1), "Sweep finished (nu_end reached).");
      if (selected_contact_) ImGui::Text("selected contact %d-%d: force %.5g", selected_contact_->i, selected_contact_->j, selected_contact_->force);
    }

    if (ImGui::CollapsingHeader("Live settings", ImGuiTreeNodeFlags_DefaultOpen) && st) {
      for (const LiveValue& v : st->parameters) {
        const LiveParameter& p = *v.parameter;
        if (p.kind == LiveKind::Toggle) {
          bool on = v.value != 0.0;
          if (ImGui::Checkbox(p.label, &on)) sim_->post(command::SetParameter{p.key, on ? 1.0 : 0.0});
          continue;
        }
        double value = v.value;
        if (slider_log(p.label, value, v.lo, v.hi, "%.3g")) sim_->post(command::SetParameter{p.key, value});
      }
      bool max_speed = st->target_real_time_factor <= 0;
      if (ImGui::Checkbox("as fast as possible", &max_speed)) sim_->post(command::SetSpeed{max_speed ? 0.0 : speed_});
      if (!max_speed && slider_log("real-time factor", speed_, 0.1, 1e5, "%.3g")) sim_->post(command::SetSpeed{speed_});
    }

    if (ImGui::CollapsingHeader("Scene")) {  // closed at first, so the plots fit a 900-pixel window
      const auto presets = preset_names();
      if (ImGui::BeginCombo("preset", scene_name_.c_str())) {
        for (const auto& p : presets)
          if (ImGui::Selectable(p.c_str(), p == scene_name_)) load_named(p);
        ImGui::EndCombo();
      }
      ImGui::InputText("file", path_buffer_, sizeof path_buffer_);
      if (ImGui::Button("Load")) load_named(path_buffer_);
      ImGui::SameLine();
      if (ImGui::Button("Save")) {
        const std::string err = save_text_file(path_buffer_, scene_to_toml(settings_with_live()));
        notice_ = err.empty() ? std::string("saved ") + path_buffer_ + " (the previous file, if any, kept as .bak)" : err;
      }
      ImGui::InputInt("N grains", &edit_.grains.count);
      ImGui::InputDouble("W width", &edit_.box.width, 1.0, 5.0, "%.2f");
      int seed = static_cast<int>(edit_.grains.radii.seed);
      if (ImGui::InputInt("seed", &seed)) edit_.grains.radii.seed = static_cast<std::uint64_t>(std::max(0, seed));
      int mode = edit_.protocol.mode == CompressionMode::Jump ? 0 : 1;
      if (ImGui::Combo("compression", &mode, "jump (seed)\0affine\0")) edit_.protocol.mode = mode == 0 ? CompressionMode::Jump : CompressionMode::Affine;
      if (ImGui::Button("Apply and reset")) {
        const auto problems = edit_.validate();
        if (problems.empty()) reset(edit_);
        else load_error_ = problems.front();
      }
    }

    if (ImGui::CollapsingHeader("Drawing")) {
      if (ImGui::BeginCombo("colour map", render_options_.colormap.c_str())) {
        for (const auto& n : render::colormap_names())
          if (ImGui::Selectable(n.c_str(), n == render_options_.colormap)) render_options_.colormap = n;
        ImGui::EndCombo();
      }
      bool fixed = render_options_.force_scale.mode == render::ForceScale::Mode::Fixed;
      if (ImGui::Checkbox("fixed force scale", &fixed)) {
        render_options_.force_scale.mode = fixed ? render::ForceScale::Mode::Fixed : render::ForceScale::Mode::Max;
        if (fixed && render_options_.force_scale.value <= 0) render_options_.force_scale.value = frame_ ? std::max(1e-6f, frame_->snapshot.max_force) : 0.1;
      }
      if (fixed) slider_log("force scale", render_options_.force_scale.value, 1e-5, 10.0, "%.3g");
      int by = static_cast<int>(render_options_.color_by);
      if (ImGui::Combo("grain colour", &by, "plain\0contact count\0rattlers\0net force\0")) render_options_.color_by = static_cast<render::ColorBy>(by);
      ImGui::Checkbox("contacts", &show_contacts_);
      ImGui::SameLine();
      ImGui::Checkbox("rattlers", &show_rattlers_);
      ImGui::SameLine();
      ImGui::Checkbox("walls", &show_walls_);
      if (ImGui::Button("Reset view")) zoom_ = 1.0, pan_x_ = pan_y_ = 0.0;
      ImGui::TextDisabled("wheel: zoom   right drag: pan   hover: grain   click: contact");
    }

    if (ImGui::CollapsingHeader("Plots", ImGuiTreeNodeFlags_DefaultOpen) && st) draw_plots(*st);
    ImGui::End();
  }

  void draw_plots(const LiveStatus& st) {
    Series z{{}, {}, IM_COL32(120, 190, 255, 255), "Z"}, znr{{}, {}, IM_COL32(255, 170, 60, 255), "Z rattler-free"};
    Series p{{}, {}, IM_COL32(140, 220, 140, 255), "P walls"}, residual{{}, {}, IM_COL32(220, 140, 220, 255), "ledger residual"};
    for (const Measurement& m : st.rows) {
      z.x.push_back(m.nu), z.y.push_back(m.z);
      znr.x.push_back(m.nu), znr.y.push_back(m.z_rattler_free);
      p.x.push_back(m.nu), p.y.push_back(0.5 * (m.pressure_top + m.pressure_bottom));
      residual.x.push_back(m.nu), residual.y.push_back(m.ledger_residual);
    }
    std::optional<double> nu_c;
    if (st.rows.size() >= 2) {
      const NuCEstimate est = estimate_nu_c(st.rows, NuCOptions{settings_.box.boundary == Boundary::Periodic});
      if (est.found) nu_c = est.nu_c, ImGui::TextWrapped("%s", est.summary.c_str());
    }
    line_plot({"z_plot", {0, 120}, false, std::nullopt, nu_c, "nu"}, {z, znr});
    line_plot({"p_plot", {0, 100}, false, std::nullopt, nu_c, "nu"}, {p});
    Series ke{{}, {}, IM_COL32(230, 230, 120, 255), "mean E_k"};
    for (const auto& [t, e] : st.kinetic_history) ke.x.push_back(t), ke.y.push_back(e);
    line_plot({"ke_plot", {0, 100}, true, st.settings.protocol.relaxation_threshold, std::nullopt, "time"}, {ke});
    line_plot({"ledger_plot", {0, 80}, false, std::nullopt, std::nullopt, "nu"}, {residual});
  }

  void message_box(const char* title, const std::string& text, std::string* dismiss) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.4f, 1.0f));
    ImGui::TextWrapped("%s: %s", title, text.c_str());
    ImGui::PopStyleColor();
    if (dismiss && ImGui::SmallButton("Dismiss")) dismiss->clear();
  }

  // The running settings, live changes included (the engine's one truth).
  Settings settings_with_live() const { return frame_ ? frame_->status.settings : settings_; }

  void toggle_play(bool running) { sim_->post(running ? Command{command::Pause{}} : Command{command::Play{}}); }

  void reset(const Settings& s) {
    settings_ = s;
    edit_ = s;
    sim_->post(command::Reset{s});
    sim_->post(command::Play{});
  }

  void load_named(const std::string& name) {
    try {
      const Settings s = resolve_scene(name, {});
      scene_name_ = name;
      reset(s);
      load_error_.clear();
    } catch (const Error& e) {
      load_error_ = e.what();
    }
  }

  void toggle_recording() {
    if (!recording_) {
      record_dir_ = "granular-recording-" + timestamp();
      std::error_code ec;
      std::filesystem::create_directories(record_dir_, ec);
      if (ec) return void(notice_ = "cannot create " + record_dir_ + ": " + ec.message());
      recording_ = true;
      record_frames_ = 0;
      return;
    }
    recording_ = false;
    if (std::system("command -v ffmpeg >/dev/null 2>&1") == 0) {
      const std::string cmd = "ffmpeg -loglevel error -y -framerate 30 -i '" + record_dir_ + "/frame_%05d.png' -pix_fmt yuv420p -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' '" + record_dir_ + ".mp4'";
      notice_ = std::system(cmd.c_str()) == 0 ? "recorded " + record_dir_ + ".mp4" : "ffmpeg failed; the frames are in " + record_dir_;
    } else {
      notice_ = "frames saved in " + record_dir_ + " (install ffmpeg, apt-get install ffmpeg, for an MP4)";
    }
  }

  void handle_keys() {
    if (ImGui::GetIO().WantCaptureKeyboard) return;
    // ImGui 1.86 with the GLFW backend indexes keys by GLFW key code.
    if (ImGui::IsKeyPressed(GLFW_KEY_SPACE)) press("space");
    if (ImGui::IsKeyPressed(GLFW_KEY_S)) press("s");
    if (ImGui::IsKeyPressed(GLFW_KEY_R)) press("r");
    if (ImGui::IsKeyPressed(GLFW_KEY_P)) press("p");
  }

  void press(const std::string& key) {
    if (key == "space") toggle_play(frame_ && frame_->status.running);
    else if (key == "s") sim_->post(command::SingleStep{});
    else if (key == "r") reset(settings_);
    else if (key == "p") screenshot_request_ = "granular-" + timestamp() + ".png";
  }

  void after_frame(int fb_w, int fb_h) {
    if (!screenshot_request_.empty()) {
      try {
        render::write_png(screenshot_request_, read_window(gl_, fb_w, fb_h));
        notice_ = "screenshot " + screenshot_request_;
      } catch (const std::exception& e) {
        notice_ = e.what();
      }
      screenshot_request_.clear();
    }
    if (recording_) {
      char name[64];
      std::snprintf(name, sizeof name, "/frame_%05d.png", record_frames_++);
      try {
        render::write_png(record_dir_ + name, read_window(gl_, fb_w, fb_h));
      } catch (const std::exception& e) {
        notice_ = e.what();
        recording_ = false;
      }
    }
  }

  // Median frame time and rate, with the scene's size (the GUI's frame-rate benchmark).
  void write_frame_times(const std::string& path) {
    std::vector<double> t = frame_seconds_;
    if (t.empty()) return;
    std::sort(t.begin(), t.end());
    const double median = t[t.size() / 2];
    if (std::FILE* f = std::fopen(path.c_str(), "w")) {
      std::fprintf(f, "grains,frames,median_frame_ms,fps,engine_steps_per_second\n%zu,%zu,%.3f,%.2f,%.4g\n",
                   frame_ ? frame_->snapshot.x.size() : 0, t.size(), 1e3 * median, 1.0 / median,
                   frame_ ? frame_->status.steps_per_second : 0.0);
      std::fclose(f);
    }
  }

  void run_script() {
    using Clock = std::chrono::steady_clock;
    while (next_action_ < script_.size()) {
      const ScriptAction& a = script_[next_action_];
      if (a.verb == "wait" || a.verb == "frames") {
        if (!waiting_) waiting_ = true, wait_until_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(a.verb == "wait" ? a.number : 0)), wait_frames_ = frames_ + static_cast<long long>(a.verb == "frames" ? a.number : 0);
        if (Clock::now() < wait_until_ || frames_ < wait_frames_) return;
        waiting_ = false;
      } else if (a.verb == "until_nu") {
        if (!frame_ || (frame_->status.nu < a.number && !frame_->status.done)) return;
      } else if (a.verb == "fps") {
        write_frame_times(a.name);
      } else if (a.verb == "key") {
        press(a.name);
      } else if (a.verb == "set") {
        if (a.name == "speed") sim_->post(command::SetSpeed{a.number});
        else sim_->post(command::SetParameter{a.name, a.number});
      } else if (a.verb == "screenshot") {
        screenshot_request_ = a.name;
        ++next_action_;
        return;  // taken after the next frame is drawn
      } else if (a.verb == "quit") {
        glfwSetWindowShouldClose(window_, GLFW_TRUE);
      }
      ++next_action_;
    }
  }

  GLFWwindow* window_;
  const render::GlApi& gl_;
  render::Renderer renderer_;
  GuiOptions options_;
  Preferences prefs_;
  std::string scene_name_;
  Settings settings_, edit_;
  std::unique_ptr<SimulationThread> sim_;
  const Frame* frame_ = nullptr;
  render::RenderOptions render_options_;
  bool show_contacts_ = true, show_rattlers_ = true, show_walls_ = true;
  double zoom_ = 1.0, pan_x_ = 0.0, pan_y_ = 0.0, speed_ = 100.0;
  int scene_w_ = 1;
  std::optional<SnapshotContact> selected_contact_;
  std::string load_error_, render_error_, notice_, screenshot_request_;
  char path_buffer_[512] = {};
  bool recording_ = false;
  int record_frames_ = 0;
  std::string record_dir_;
  std::vector<ScriptAction> script_;
  std::size_t next_action_ = 0;
  bool waiting_ = false;
  std::chrono::steady_clock::time_point wait_until_;
  long long wait_frames_ = 0, frames_ = 0;
  std::vector<double> frame_seconds_;
  std::chrono::steady_clock::time_point last_frame_;
  int exit_code_ = 0;
};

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
    ImGui_ImplGlfw_InitForOpenGL(window, true);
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
