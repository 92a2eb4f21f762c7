// The window's application: one frame at a time, the engine on its own thread.
//
// Design note. The main thread owns the window, ImGui and the renderer; the
// engine runs on a SimulationThread. Each frame the GUI asks for a frame, takes
// the newest one if there is one (a pointer swap under a lock), and draws it; it
// never touches the engine's state and never waits for it. Every control becomes
// a Command: live parameters by their scene key (the engine's table,
// live_parameters.hpp), settings that need a new experiment edited on a copy and
// sent as a Reset. The window is regions (layout.hpp) that resize together;
// messages have a fixed place at the top of the panel, so no control moves when
// one appears. Keys are read as events (input.hpp). Errors from the engine arrive
// in the frame's status: the engine is paused, the reason is shown, the GUI runs on.
//
// app.cpp has the frame loop, the drawing, the mouse and the keys; panel.cpp the
// panel's sections and the status bar; mechanics_view.cpp the Mechanics section
// and the modes drawn on the grains.
#pragma once

#include <array>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "granular/settings.hpp"
#include "granular/simulation_thread.hpp"
#include "gui/controls.hpp"
#include "gui/ensemble_view.hpp"
#include "gui/frame_times.hpp"
#include "gui/gui_app.hpp"
#include "gui/gui_prefs.hpp"
#include "gui/gui_script.hpp"
#include "gui/layout.hpp"
#include "gui/lesson.hpp"
#include "gui/output.hpp"
#include "gui/plots.hpp"
#include "render/offscreen.hpp"
#include "render/renderer.hpp"

struct GLFWwindow;

namespace granular::gui {

class GuiApp {
 public:
  GuiApp(GLFWwindow* window, const render::GlApi& gl, const GuiOptions& options, Preferences prefs);
  int run();  // until the window closes; 0, preferences saved

 private:
  // app.cpp
  void frame();
  void draw_drawing();
  void handle_mouse();
  void draw_annotation();
  void process_keys();
  void press(int key, int mods);
  void after_frame();
  void run_script();
  render::View current_view() const;
  std::optional<std::pair<double, double>> mouse_world() const;
  void fit_view();
  double fb_scale() const;
  void write_state(const std::string& path) const;

  // panel.cpp
  void draw_panel();
  void draw_status_bar();
  void section_messages();
  void sweep_row();
  void section_run();
  void section_lesson();
  void section_live();
  void section_scene();
  void section_drawing();
  void section_plots();
  // The plots themselves: in the panel (section_plots) or in their own window
  // docked under or beside the drawing (draw_plot_window), `columns` side by side.
  void plots_body(float main_height, float small_height, int columns);
  void draw_plot_window();
  void section_results();
  void section_ensemble();
  std::vector<render::PlotMarker> nu_markers(bool with_nu_c) const;  // nu_c and nu_J on the plots, named

  // mechanics_view.cpp
  void section_mechanics();
  void shear_plot(const char* id, float height);  // G against nu, the states measured
  void mechanics_wanted(bool on);  // tells the engine when it changes
  // The newest measurement with numbers, or null; stale when the state on screen is another.
  const LiveMechanics* mechanics() const;
  void take_mechanics();  // once a frame
  bool mechanics_stale() const;
  // A mode is drawn now (arrows or animation): a result with modes, of the state on screen.
  bool mode_shown() const;
  // The snapshot with the grains moved along the mode (the animation), into `out`.
  void animate_snapshot(const Snapshot& in, Snapshot& out) const;
  double animation_phase() const;  // radians
  void draw_mode_arrows();
  void after_swap();  // the Mechanics' latency: numbers drawn in the frame just shown

  // actions
  void toggle_play();
  void single_step();
  void reset(const Settings& s);
  void load_named(const std::string& name);
  void open_ensemble(const std::string& dir);
  void save_scene();
  void request_screenshot() { screenshot_wanted_ = true; }
  void export_frame();  // the state now as .xyz, .vtp, .dump and .csv in the output folder
  void toggle_recording();
  void apply_scene_edits();
  bool finishing_before_quit();
  void notice(std::string text) { notice_ = std::move(text), ++notice_serial_; }
  // Where the last ImGui item is, under a name the X-event tests can click on
  // (written to GRANULAR_GUI_STATE with the rest of the state).
  void note(const std::string& name);

  const LiveStatus* status() const { return frame_ ? &frame_->status : nullptr; }
  // Running as the window shows it: a Play or Pause just pressed shows at once,
  // before the engine's next frame confirms it.
  bool shown_running() const;

  GLFWwindow* window_;
  const render::GlApi& gl_;
  render::Renderer renderer_;
  GuiOptions options_;
  Preferences prefs_;
  std::string scene_name_;
  Settings settings_, edit_;
  std::unique_ptr<SimulationThread> sim_;
  const Frame* frame_ = nullptr;
  Regions regions_;

  // Drawing and picking. The draw list is rebuilt only when what it shows changed
  // (a new engine frame, the view, the options, the size): at 10^5 grains building
  // it costs more than drawing it.
  render::RenderOptions render_options_;
  render::DrawList list_;
  std::string list_key_;
  // A slow drawing is rasterised into this target when its list changes, and
  // copied to the window every frame: a frame that only redraws the panel (a
  // button, a hover read-out) does not rasterise 10^5 grains again. When that
  // takes longer than a 15th of a second (10^5 grains on a software rasteriser),
  // new engine frames are asked for only after as long again, so the panel answers
  // between canvas updates (a button shows its new state in a cheap frame, not
  // sooner) and the canvas gets at most half the time. Below a 15th of a second
  // every engine frame is drawn.
  std::unique_ptr<render::OffscreenTarget> canvas_;
  bool canvas_redrawn_ = false;            // in this frame
  long long canvas_frames_ = 0;            // canvas updates so far
  double canvas_interval_ = 0;             // seconds between engine-frame requests (0: every frame)
  std::chrono::steady_clock::time_point last_canvas_;
  bool show_contacts_ = true, show_walls_ = true, backbone_ = false;
  double zoom_ = 1.0, pan_x_ = 0.0, pan_y_ = 0.0;
  int hover_ = -1;
  ImVec2 grain_tip_size_{0, 0};  // the hovered grain's numbers as last drawn
  std::optional<SnapshotContact> selected_;
  void follow_selection();  // the selected contact as it is in the snapshot now
  // Poke: the grain held by the mouse, pulled by a bounded spring (World's Poke).
  int poke_grain_ = -1;
  bool poke_dragging_ = false;
  double poke_press_x_ = 0, poke_press_y_ = 0;
  float poke_drag_px_ = 3;              // how far the pointer goes before a press becomes a pull
  double poke_from_x_ = 0, poke_from_y_ = 0;  // the grain where it was grabbed (world)
  double poke_moved_ = 0;               // how far it has moved since (x0)
  static constexpr double kPokeStiffness = 0.1;  // in k_n: the spring to the cursor
  // In k_n x0, reached 0.1 x0 from the grain: below the contact forces of a packing
  // past nu_c, so a rigid one holds the grain however far or fast the drag (the seed
  // at nu = 0.88: it moves 0.04 x0) while a loose one lets it go (2.3 x0 in the same
  // time at 0.80; Poke.BoundedForceResistedByARigidPackingOnly).
  static constexpr double kPokeMaxForce = 0.01;

  // Panel.
  LiveControls controls_;
  Lesson lesson_;
  bool lesson_on_ = false;
  double lesson_pace_ = 3.0;  // seconds each state at rest stays on screen in the lesson
  std::string lesson_pace_text_;  // what the lesson says of its pace, as last drawn
  void send_lesson() { sim_->post(command::Lesson{lesson_on_, lesson_pace_, true}); }
  double speed_ = 100.0;
  std::optional<bool> pending_running_;
  long long pending_serial_ = 0;  // the frame that was newest when it was pressed
  double jam_tolerance_ = 1e-3;
  bool plots_from_nu_j_ = false;
  std::array<float, 2> plot_window_scroll_{};  // the docked plots' scroll and its most, as last drawn
  std::string path_;  // the scene file the Scene section loads and saves
  int results_columns_ = 0;  // columns of the Results table as last drawn (0: closed), for the tests' state
  bool results_open_ = false;
  float panel_scroll_max_ = 0;  // how far the panel scrolls (0: all of it in view), as last drawn  // the Results section was open in the last frame
  std::array<float, 2> results_scroll_{};  // the table's scroll and its most, as last drawn
  std::string load_error_, render_error_, notice_;
  long long notice_serial_ = 0;
  std::array<std::string, 7> message_keys_;  // each message slot's text as last drawn (section_messages)
  // An ensemble's folder shown over the drawing (ensemble_view.hpp).
  EnsembleView ensemble_;
  std::string ensemble_dir_, ensemble_error_;

  // Output.
  bool screenshot_wanted_ = false;
  std::string script_screenshot_;  // a script's screenshot path, else the output folder
  Recorder recorder_;
  long long saved_serial_ = 0;  // the engine's last SaveFrame answer shown

  // Script (tests) and timing.
  std::vector<ScriptAction> script_;
  std::size_t next_action_ = 0;
  bool waiting_ = false;
  std::chrono::steady_clock::time_point wait_until_;
  long long wait_frames_ = 0, frames_ = 0;
  FrameTimes frame_times_;  // since the last fps line of a script
  long long canvas_frames_timed_ = 0;  // canvas_frames_ at that line
  std::chrono::steady_clock::time_point last_frame_;
  double fps_ = 0;
  bool quit_ = false;
  std::chrono::steady_clock::time_point quit_asked_;  // a quit that waits for a recording
  int window_w_ = 0, window_h_ = 0;  // the window's size in the last frame
  std::map<std::string, Rect> widgets_;
  std::vector<std::string> plot_titles_;
  std::vector<std::string> markers_shown_;
  std::vector<std::string> status_items_;  // the status bar's items as last drawn  // the Z plot's marker labels, for the tests' state

  // Mechanics (mechanics_view.cpp).
  static constexpr int kModes = 8;  // lowest non-trivial modes asked for
  bool mechanics_open_ = false;     // the section was open in the last frame
  bool lesson_opened_mechanics_ = false;  // in chapter 4, which opened the section as it began
  std::optional<bool> mechanics_sent_;  // what the engine was last told
  std::shared_ptr<const LiveMechanics> mechanics_latest_;  // this frame's (take_mechanics)
  bool mode_arrows_ = true, animate_ = false;
  int mode_ = 0;
  std::chrono::steady_clock::time_point animate_since_;
  int arrows_drawn_ = 0;
  double arrow_max_px_ = 0;
  long long mechanics_drawn_serial_ = 0, mechanics_shown_serial_ = 0;  // numbers drawn / on screen
  // Per state shown: seconds from its coming to rest to its numbers on screen
  // (a swap), and what it was (the benchmark, bench_gui_mechanics.py, reads them).
  struct MechanicsShown {
    double nu, latency, seconds, queued, delivered;  // delivered: from the result to the screen
    int backbone;
  };
  std::vector<MechanicsShown> mechanics_latencies_;
};

}  // namespace granular::gui
