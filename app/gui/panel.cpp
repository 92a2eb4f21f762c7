// The panel's sections and the status bar (app.hpp).
#include <imgui.h>
#include <imgui_stdlib.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "granular/measurement.hpp"
#include "granular/nu_c.hpp"
#include "granular/presets.hpp"
#include "granular/rest.hpp"
#include "gui/app.hpp"
#include "gui/plots.hpp"
#include "render/colormap.hpp"

namespace granular::gui {
namespace {

const ImVec4 kRed{1.0f, 0.45f, 0.4f, 1.0f};
const ImVec4 kGreen{0.5f, 0.9f, 0.5f, 1.0f};
const ImVec4 kWatch{1.0f, 0.85f, 0.3f, 1.0f};

// SameLine() only if an item `width` wide still fits the window; else a new line.
void same_line_if_fits(float width) {
  const ImGuiStyle& style = ImGui::GetStyle();
  const float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
  if (ImGui::GetItemRectMax().x + style.ItemSpacing.x + width <= right) ImGui::SameLine();
}
float button_width(const char* label) {
  return ImGui::CalcTextSize(label, nullptr, true).x + 2 * ImGui::GetStyle().FramePadding.x;
}

// A choice among an enum's values, labelled from its table (settings.hpp).
template <NamedEnum E>
bool enum_combo(const char* label, E& value) {
  static const std::vector<const char*> labels = [] {
    std::vector<const char*> v;
    for (const EnumName<E>& n : enum_names<E>) v.push_back(n.label);
    return v;
  }();
  int i = 0;
  while (i < static_cast<int>(labels.size()) && enum_names<E>[static_cast<std::size_t>(i)].value != value) ++i;
  if (!ImGui::Combo(label, &i, labels.data(), static_cast<int>(labels.size()))) return false;
  value = enum_names<E>[static_cast<std::size_t>(i)].value;
  return true;
}

// A tooltip of a sentence or two, wrapped to a readable width that also fits a
// small window (a long line ran off the screen's edge at 800 x 600).
void wrapped_tooltip(const std::string& text) {
  const float width = std::min(32.0f * ImGui::GetFontSize(), 0.9f * ImGui::GetIO().DisplaySize.x);
  ImGui::BeginTooltip();
  ImGui::PushTextWrapPos(width);
  ImGui::TextUnformatted(text.c_str());
  ImGui::PopTextWrapPos();
  ImGui::EndTooltip();
}

// A sweep's plot: "no data yet" until it has a state.
render::PlotSpec plot_spec(std::string x_title, std::string y_title, bool log = false) {
  render::PlotSpec p;
  p.x = {std::move(x_title), log};
  p.y = {std::move(y_title), log};
  p.empty_note = "no data yet";
  return p;
}

// The certificate of a recorded state, in one line.
std::string certificate_line(const Measurement& m) {
  return fmt::format("nu {:.4f}: {}", m.nu, rest_summary(m));
}

}  // namespace

void GuiApp::draw_panel() {
  const Rect& r = regions_.panel;
  ImGui::SetNextWindowPos({r.x, r.y}, ImGuiCond_Always);
  ImGui::SetNextWindowSize({r.w, r.h}, ImGuiCond_Always);
  // The scrollbar's room is always kept: a panel whose content width changed as
  // the scrollbar came and went rewrapped the button row (#30 item 12: Record,
  // Find nu_J and Lesson dropped 21 px when a section opened).
  ImGui::Begin("granular", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_AlwaysVerticalScrollbar);
  panel_scroll_max_ = ImGui::GetScrollMaxY();
  section_messages();
  section_run();
  if (lesson_on_) section_lesson();
  section_live();
  section_mechanics();
  section_scene();
  section_ensemble();
  section_drawing();
  section_plots();
  section_results();
  ImGui::End();
}

// A fixed box: what went wrong or what just happened, and what to do when the
// sweep is finished. Its height never changes, so the controls below never move.
// Every line wraps inside it, and when a message appears or changes the box
// scrolls to its first line, so the newest is in sight however many came before
// (#30 item 3: after three screenshots the newest was below the fold, a long
// refusal showed from its middle); the older ones are a scroll away.
void GuiApp::section_messages() {
  const LiveStatus* st = status();
  // A compact window keeps three lines of it: the newest is always at its top.
  const float h = (regions_.compact ? 3.2f : 5.2f) * ImGui::GetTextLineHeightWithSpacing();
  ImGui::BeginChild("messages", {0, h}, true);
  ImGui::PushTextWrapPos(0);
  // Before each message's first item: whether it is new or changed since the last frame.
  auto fresh = [&](int slot, const std::string& key) {
    const bool changed = message_keys_[slot] != key;
    message_keys_[slot] = key;
    return changed && !key.empty();
  };
  // After that item: a new message's first line goes to the top of the box.
  auto show = [&](bool is_new) {
    if (is_new) ImGui::SetScrollHereY(0.0f);
  };
  auto red = [&](const std::string& text) {
    ImGui::PushStyleColor(ImGuiCol_Text, kRed);
    ImGui::TextWrapped("%s", text.c_str());
    ImGui::PopStyleColor();
  };
  if (!load_error_.empty()) {
    const bool n = fresh(0, load_error_);
    red("Could not load the scene: " + load_error_);
    show(n);
    if (ImGui::SmallButton("Dismiss##load")) load_error_.clear();
  } else {
    fresh(0, "");
  }
  if (st && !st->message.empty()) {
    const bool n = fresh(1, st->message);
    red("Paused: " + st->message);
    show(n);
  } else {
    fresh(1, "");
  }
  if (!render_error_.empty()) {
    const bool n = fresh(2, render_error_);
    red("Drawing failed: " + render_error_);
    show(n);
  } else {
    fresh(2, "");
  }
  if (!ensemble_error_.empty()) {
    const bool n = fresh(3, ensemble_error_);
    red("Could not open the ensemble: " + ensemble_error_);
    note("ensemble_error");
    show(n);
    if (ImGui::SmallButton("Dismiss##ensemble")) ensemble_error_.clear();
  } else {
    fresh(3, "");
  }
  if (st && st->done) {
    const double nu_end = st->settings.protocol.nu_end;
    const std::string line = fmt::format("Sweep finished at nu = {:.4f} ({}).", st->nu,
                                         st->direction > 0 ? "nu_end reached" : "back at nu_start");
    const bool n = fresh(4, line);
    ImGui::PushStyleColor(ImGuiCol_Text, kGreen);
    ImGui::TextWrapped("%s", line.c_str());
    ImGui::PopStyleColor();
    note("sweep_finished");
    show(n);
    (void)nu_end;
  } else {
    fresh(4, "");
  }
  if (st && st->jam.running) {
    // Probing, neither end is known yet; descending from the first jammed state,
    // only the upper one (jamming.hpp).
    const double lo = st->jam.nu_unjammed, hi = st->jam.nu_jammed;
    const std::string where = !std::isnan(lo) && !std::isnan(hi) ? fmt::format("between {:.5f} and {:.5f}", lo, hi)
                              : !std::isnan(hi)                    ? fmt::format("jammed at {:.5f}, going down", hi)
                                                                   : std::string("probing the grid");
    const bool n = fresh(5, "finding");  // its progress changes every frame: new once, as it starts
    ImGui::TextWrapped("Finding nu_J: %s, trial %d at %.5f", where.c_str(), st->jam.trials + 1, st->jam.trial_nu);
    show(n);
  } else if (st && !st->jam.result.empty()) {
    const bool n = fresh(5, st->jam.result);
    ImGui::TextWrapped("%s", st->jam.result.c_str());
    show(n);
  } else {
    fresh(5, "");
  }
  if (!notice_.empty()) {
    const bool n = fresh(6, std::to_string(notice_serial_));  // the same words again are news again
    ImGui::TextWrapped("%s", notice_.c_str());
    note("notice");
    show(n);
  } else {
    fresh(6, "");
  }
  if (load_error_.empty() && (!st || st->message.empty()) && render_error_.empty() && notice_.empty() &&
      ensemble_error_.empty() &&
      !(st && (st->done || st->jam.running || !st->jam.result.empty())))
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled)),
        ImGui::TextWrapped("Messages appear here: why the engine paused, what was saved where."),
        ImGui::PopStyleColor();
  ImGui::PopTextWrapPos();
  ImGui::EndChild();
  note("messages");
  sweep_row();
}

// Where the sweep goes next, in a row of its own under the messages: in the
// message box a newer message scrolled these buttons out of sight (a screenshot
// after the sweep hid "Compress again"). Always there, enabled when they apply.
void GuiApp::sweep_row() {
  const LiveStatus* st = status();
  const bool done = st && st->done, down = st && st->direction < 0;
  const double next = st ? std::min(0.99, st->settings.protocol.nu_end + 0.05) : 0.9;
  ImGui::BeginDisabled(!(done && !down));
  const float extend_w = button_width("Extend to nu = 0.00");
  if (ImGui::Button(fmt::format("Extend to nu = {:.2f}###extend", next).c_str(), {extend_w, 0}))
    sim_->post(command::Extend{next});
  note("extend");
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    wrapped_tooltip("Once the sweep has reached nu_end: compress on, 0.05 further.");
  ImGui::SameLine();
  ImGui::BeginDisabled(!st || st->phase.rfind("approach", 0) == 0);
  const float reverse_w = std::max(button_width("Decompress"), button_width("Compress again"));
  if (ImGui::Button(down ? "Compress again###reverse" : "Decompress###reverse", {reverse_w, 0}))
    sim_->post(command::Reverse{});
  note("reverse");
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    wrapped_tooltip(down ? "Compress again from here, state by state on the same grid, up to nu_end."
                         : "Decompress from here, state by state on the same grid, down to nu_start: watch G fall "
                           "to 0 at nu_J (Mechanics).");
}

void GuiApp::section_run() {
  const LiveStatus* st = status();
  const bool running = shown_running();
  // Buttons whose label changes keep the width of their longest label, so that
  // the ones after them never wrap to another row when it changes.
  const float play_w = std::max(button_width("Pause (space)"), button_width("Play (space)"));
  if (ImGui::Button(running ? "Pause (space)###play" : "Play (space)###play", {play_w, 0})) toggle_play();
  note("play");
  same_line_if_fits(button_width("Step (s)"));
  if (ImGui::Button("Step (s)")) single_step();
  note("step");
  same_line_if_fits(button_width("Reset (r)"));
  if (ImGui::Button("Reset (r)")) reset(settings_);
  note("reset");
  same_line_if_fits(button_width("Screenshot (p)"));
  if (ImGui::Button("Screenshot (p)")) request_screenshot();
  note("screenshot");
  same_line_if_fits(button_width("Export frame (e)"));
  if (ImGui::Button("Export frame (e)")) export_frame();
  note("export_frame");
  if (ImGui::IsItemHovered())
    wrapped_tooltip("The state now, in full precision, into the output folder: extended XYZ (OVITO, ASE), VTK .vtp "
                    "(ParaView), its contacts as LAMMPS dump local, and the configuration CSV.");
  // The frame count goes inside the button, as wide as a six-digit count, so
  // that nothing after it moves while it counts.
  const float record_w = std::max(button_width("Stop (999999 frames)"), button_width("Record"));
  const std::string record_label =
      recorder_.recording() ? fmt::format("Stop ({} frames)###record", recorder_.frames()) : "Record###record";
  if (ImGui::Button(record_label.c_str(), {record_w, 0})) toggle_recording();
  note("record");
  same_line_if_fits(button_width("Cancel nu_J"));
  if (st && st->jam.running) {
    if (ImGui::Button("Cancel nu_J")) sim_->post(command::CancelJamming{});
  } else if (ImGui::Button("Find nu_J")) {
    sim_->post(command::FindJamming{jam_tolerance_});
  }
  note("find_nu_j");
  if (ImGui::IsItemHovered())
    wrapped_tooltip(fmt::format("The jamming point of the packing now: copies of it compressed until one jams, then "
                                "that one decompressed, each relaxed to rest, bisecting to {:.0e} in nu (O'Hern et al. "
                                "2003). The sweep waits meanwhile.",
                                jam_tolerance_));
  same_line_if_fits(button_width("Lesson") + ImGui::GetFrameHeight());
  if (ImGui::Checkbox("Lesson", &lesson_on_)) {
    lesson_.restart();
    backbone_ = lesson_on_ || backbone_;
    send_lesson();
  }
  note("lesson");
  ImGui::PushTextWrapPos(0);
  ImGui::TextDisabled("quit: Ctrl+Q   fit view: f   drag a grain to pull it");
  ImGui::PopTextWrapPos();
}

// The chapter's words in a box as tall as the longest chapter's, then the pace
// and the plot of G: no control below moves when the chapter changes (#30 item
// 12: chapters of different lengths moved every slider by 13-37 px).
void GuiApp::section_lesson() {
  const Chapter c = lesson_.chapter();
  ImGui::Separator();
  const float wrap = ImGui::GetContentRegionAvail().x - 2 * ImGui::GetStyle().WindowPadding.x;
  float text_h = 0;
  for (const char* t : Lesson::texts()) text_h = std::max(text_h, ImGui::CalcTextSize(t, nullptr, false, wrap).y);
  const float line = ImGui::GetTextLineHeightWithSpacing();
  // The title, the longest text, a "now" line and the pace of up to 6 lines together.
  const float h = text_h + 7.2f * line;
  ImGui::BeginChild("lesson_text", {0, h}, false);
  ImGui::TextColored(kWatch, "%s", c.title);
  ImGui::TextWrapped("%s", c.text);
  if (!c.now.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, kWatch);
    ImGui::TextWrapped("%s", c.now.c_str());
    ImGui::PopStyleColor();
    note("lesson_now");
  }
  const LiveStatus* st = status();
  lesson_pace_text_ =
      st && st->pace_hold_left > 0
          ? fmt::format("Pace: this state stays on screen {:.1f} s more, then the packing moves on.", st->pace_hold_left)
      : lesson_pace_ > 0 ? fmt::format("Pace: each state at rest stays on screen {:.3g} s.", lesson_pace_)
                         : std::string("Pace: each state moves on as soon as it is at rest.");
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::TextWrapped("%s", lesson_pace_text_.c_str());
  ImGui::PopStyleColor();
  ImGui::EndChild();
  note("lesson_text");
  ImGui::SetNextItemWidth(-ImGui::CalcTextSize("relaxation threshold").x - ImGui::GetStyle().ItemInnerSpacing.x);
  float pace = static_cast<float>(lesson_pace_);
  watch_typing("seconds per state");
  const bool moved = ImGui::SliderFloat("seconds per state", &pace, 0.0f, 10.0f, "%.1f s");
  if (const std::string dropped = typed_refusal("seconds per state"); !dropped.empty())
    notice(refusal_text("seconds per state (the lesson's pace)", dropped, 0, 10, "s"));
  else if (moved) lesson_pace_ = pace;
  if (ImGui::IsItemDeactivatedAfterEdit()) send_lesson();
  note("lesson_pace");
  if (ImGui::IsItemHovered())
    wrapped_tooltip("How long each state at rest stays on screen before the packing is compressed on: the lesson's "
                    "pace. A state of the teaching scene relaxes in a fifth of a second, too fast to follow.");
  shear_plot("lesson_shear_plot", 60);  // in view with the text, whatever the window
  ImGui::Separator();
}

void GuiApp::section_live() {
  const LiveStatus* st = status();
  if (!ImGui::CollapsingHeader("Live settings", ImGuiTreeNodeFlags_DefaultOpen) || !st) return;
  controls_.set_labels_above(regions_.panel.w < 420.0f * regions_.scale);
  controls_.draw(
      st->parameters, [&](const std::string& key, double value) { sim_->post(command::SetParameter{key, value}); },
      [&](const std::string& key) { note(key); }, [&](const std::string& message) { notice(message); });
  for (const auto& [key, f] : controls_.frames()) widgets_[key + ".frame"] = Rect{f[0], f[1], f[2], f[3]};
  bool max_speed = st->target_real_time_factor <= 0;
  if (ImGui::Checkbox("as fast as possible", &max_speed)) sim_->post(command::SetSpeed{max_speed ? 0.0 : speed_});
  note("max_speed");
  if (!max_speed) {
    const double lo = 0.1, hi = 1e5;
    const ImVec2 at = ImGui::GetCursorScreenPos();
    widgets_["speed.frame"] = Rect{at.x, at.y, ImGui::CalcItemWidth(), ImGui::GetFrameHeight()};
    std::string dropped;
    const bool moved = log_slider("real-time factor", &speed_, lo, hi, fmt::format("{:.3g}", speed_), &dropped);
    if (!dropped.empty()) notice(refusal_text("real-time factor", dropped, lo, hi, ""));
    else if (moved || ImGui::IsItemDeactivatedAfterEdit()) sim_->post(command::SetSpeed{speed_});
  }
}

void GuiApp::section_scene() {
  const bool open = ImGui::CollapsingHeader("Scene");
  note("scene_header");
  if (!open) return;
  if (ImGui::BeginCombo("preset", scene_name_.c_str())) {
    for (const auto& p : preset_names())
      if (ImGui::Selectable(p.c_str(), p == scene_name_)) load_named(p);
    ImGui::EndCombo();
  }
  ImGui::InputText("file", &path_);
  note("file");
  if (ImGui::Button("Load")) load_named(path_);
  note("load");
  ImGui::SameLine();
  if (ImGui::Button("Save")) save_scene();
  note("save");
  ImGui::InputInt("N grains", &edit_.grains.count);
  note("n_grains");
  ImGui::InputDouble("W width", &edit_.box.width, 1.0, 5.0, "%.2f");
  int seed = static_cast<int>(edit_.grains.radii.seed);
  if (ImGui::InputInt("seed", &seed)) edit_.grains.radii.seed = static_cast<std::uint64_t>(std::max(0, seed));
  enum_combo("compression", edit_.protocol.mode);
  enum_combo("relaxation", edit_.protocol.relaxation);
  if (ImGui::Button("Apply and reset")) apply_scene_edits();
  note("apply_reset");
}

void GuiApp::section_drawing() {
  const bool open = ImGui::CollapsingHeader("Drawing");
  note("drawing_header");
  if (!open) return;
  if (ImGui::BeginCombo("colour map", render_options_.colormap.c_str())) {
    for (const auto& n : render::colormap_names())
      if (ImGui::Selectable(n.c_str(), n == render_options_.colormap)) render_options_.colormap = n;
    ImGui::EndCombo();
  }
  bool fixed = render_options_.force_scale.mode == render::ForceScale::Mode::Fixed;
  const bool clicked_fixed = ImGui::Checkbox("fixed force scale", &fixed);
  note("fixed_force_scale");
  if (clicked_fixed) {
    render_options_.force_scale.mode = fixed ? render::ForceScale::Mode::Fixed : render::ForceScale::Mode::Max;
    if (fixed && render_options_.force_scale.value <= 0)
      render_options_.force_scale.value = frame_ ? std::max(1e-6f, frame_->snapshot.max_force) : 0.1;
  }
  if (fixed) {
    const double lo = 1e-6, hi = 10.0;
    const ImVec2 at = ImGui::GetCursorScreenPos();
    widgets_["force_scale.frame"] = Rect{at.x, at.y, ImGui::CalcItemWidth(), ImGui::GetFrameHeight()};
    std::string dropped;
    log_slider("force scale", &render_options_.force_scale.value, lo, hi,
               fmt::format("{:.3g} k_n x0", render_options_.force_scale.value), &dropped);
    if (!dropped.empty()) notice(refusal_text("force scale", dropped, lo, hi, "k_n x0"));
  }
  // Each choice noted, so that the X-event tests pick one as a person does.
  static const char* const colourings[] = {"plain", "contact count", "rattlers", "net force", "photoelastic"};
  const int by = static_cast<int>(render_options_.color_by);
  if (ImGui::BeginCombo("grain colour", colourings[by])) {
    for (int k = 0; k < 5; ++k) {
      if (ImGui::Selectable(colourings[k], k == by)) render_options_.color_by = static_cast<render::ColorBy>(k);
      note(std::string("grain_colour.") + colourings[k]);
    }
    ImGui::EndCombo();
  }
  note("grain_colour");
  ImGui::Checkbox("contacts", &show_contacts_);
  ImGui::SameLine();
  ImGui::Checkbox("walls", &show_walls_);
  ImGui::SameLine();
  ImGui::Checkbox("backbone (rattlers faint)", &backbone_);
  note("backbone");
  if (ImGui::Button("Fit view (f)")) fit_view();
  ImGui::TextDisabled("wheel: zoom   right drag: pan   hover: grain   click: contact");
}

void GuiApp::section_plots() {
  const LiveStatus* st = status();
  const bool open = ImGui::CollapsingHeader("Plots", ImGuiTreeNodeFlags_DefaultOpen);
  note("plots_header");
  if (!open) return;
  // Where they go; Auto docks them under the drawing on a small window (layout.hpp).
  const PlotPlace at = enum_from_name<PlotPlace>(prefs_.plots).value_or(PlotPlace::Auto);
  if (ImGui::BeginCombo("plots##place", label_of(at))) {
    for (const EnumName<PlotPlace>& n : enum_names<PlotPlace>) {
      if (ImGui::Selectable(n.label, n.value == at)) prefs_.plots = n.name;
      note(std::string("plots_place.") + n.name);  // each choice, for the X-event tests
    }
    ImGui::EndCombo();
  }
  note("plots_place");
  if (ImGui::IsItemHovered())
    wrapped_tooltip("Where the plots go. auto: under the drawing on a window smaller than 1100 x 760 (a "
                    "projector), where in this panel they would be a scroll away from the packing; here otherwise.");
  if (!st) return;
  if (regions_.plots_at != PlotPlace::Panel) {
    ImGui::TextDisabled("shown %s the drawing", regions_.plots_at == PlotPlace::Under ? "under" : "beside");
    return;
  }
  plots_body(110, 90, 1);
}

// Docked, the plots have a window of their own: side by side under the drawing
// (as many as fit 220 units wide, Z and P first, the others a scroll down), or
// stacked beside it with Z and P in view together.
void GuiApp::draw_plot_window() {
  const Rect& r = regions_.plots;
  plot_window_scroll_ = {0, 0};
  if (regions_.plots_at == PlotPlace::Panel || r.w < 2 || r.h < 2) return;
  ImGui::SetNextWindowPos({r.x, r.y}, ImGuiCond_Always);
  ImGui::SetNextWindowSize({r.w, r.h}, ImGuiCond_Always);
  ImGui::Begin("plots", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_AlwaysVerticalScrollbar | ImGuiWindowFlags_NoBringToFrontOnFocus);
  widgets_["plot_window"] = r;
  if (status()) {
    const float line = ImGui::GetTextLineHeightWithSpacing();
    const float avail = ImGui::GetContentRegionAvail().y;
    const bool under = regions_.plots_at == PlotPlace::Under;
    const int columns = under ? std::max(1, static_cast<int>(ImGui::GetContentRegionAvail().x / (220.0f * regions_.scale))) : 1;
    // A plot is its data area plus 3.4 lines of titles and ticks (plots.cpp);
    // under the drawing one row fills the window (a line kept for the nu_J
    // checkbox), beside it two plots do.
    const float rows_in_view = under ? 1.0f : 2.0f;
    const float h = std::max(50.0f, (avail - line) / rows_in_view - 3.4f * line - 2 * ImGui::GetStyle().ItemSpacing.y);
    plots_body(h, h, columns);
  }
  plot_window_scroll_ = {ImGui::GetScrollY(), ImGui::GetScrollMaxY()};
  ImGui::End();
}

void GuiApp::plots_body(float main_height, float small_height, int columns) {
  const LiveStatus* st = status();
  const bool periodic = st->settings.box.boundary == Boundary::Periodic;
  const Watch watch = lesson_on_ ? lesson_.chapter().watch : Watch::Z;
  auto emphasis = [&](Watch w, ImU32 c) { return lesson_on_ && watch == w ? IM_COL32(255, 220, 80, 255) : c; };
  std::vector<render::PlotMarker> marks = nu_markers(true);
  markers_shown_.clear();
  for (const render::PlotMarker& m : marks) markers_shown_.push_back(m.label);
  const double nu_j = st->jam.nu_j;
  if (!std::isnan(nu_j)) {
    ImGui::Checkbox("distance from nu_J, log-log", &plots_from_nu_j_);
    note("plots_from_nu_j");
  }
  const bool from_j = plots_from_nu_j_ && !std::isnan(nu_j);

  render::PlotSeries z = sweep_series("Z", emphasis(Watch::Z, IM_COL32(120, 190, 255, 255)));
  render::PlotSeries zrf = sweep_series("Z rattler-free", emphasis(Watch::ZRattlerFree, IM_COL32(255, 170, 60, 255)));
  // The way back down in rings of their own colour, as bright as the way up (#30
  // item 14: paler dots of the same colour were lost among the compression's).
  const ImU32 down_colour = IM_COL32(255, 110, 200, 255);
  render::PlotSeries z_down = sweep_series("Z, decompressing", down_colour, true);
  render::PlotSeries p = sweep_series(periodic ? "P (virial)" : "P (walls)", emphasis(Watch::Pressure, IM_COL32(140, 220, 140, 255)));
  render::PlotSeries p_down = sweep_series("decompressing", down_colour, true);
  render::PlotSeries residual = sweep_series("ledger residual", IM_COL32(220, 140, 220, 255));
  for (const Measurement& m : st->rows) {
    const double x = from_j ? m.nu - nu_j : m.nu;
    const double pressure = row_pressure(m, periodic);
    if (m.direction > 0) {
      z.x.push_back(x), z.y.push_back(from_j ? m.z_rattler_free - 4.0 : m.z);
      if (!from_j) zrf.x.push_back(x), zrf.y.push_back(m.z_rattler_free);
      p.x.push_back(x), p.y.push_back(pressure);
    } else {
      z_down.x.push_back(x), z_down.y.push_back(m.z);
      p_down.x.push_back(x), p_down.y.push_back(pressure);
    }
    residual.x.push_back(m.nu), residual.y.push_back(m.ledger_residual);
  }
  const std::string nu_axis = from_j ? "nu - nu_J" : "nu (packing fraction)";
  const bool table = columns > 1 && ImGui::BeginTable("plot_grid", columns, ImGuiTableFlags_BordersInnerV);
  auto cell = [&] {
    if (table) ImGui::TableNextColumn();
  };
  cell();
  render::PlotSpec zs = plot_spec(nu_axis, from_j ? "Z_rf - 4 (contacts per grain)" : "Z (contacts per grain)", from_j);
  if (!from_j) zs.markers = marks;
  if (from_j) z.label = "Z_rf - 4";
  zs.series = from_j ? std::vector<render::PlotSeries>{z} : std::vector<render::PlotSeries>{z, zrf, z_down};
  plot("z_plot", main_height, zs);
  note("z_plot");
  plot_titles_.push_back(zs.y.label);
  cell();
  render::PlotSpec ps = plot_spec(nu_axis, periodic ? "P, virial (k_n)" : "P on the walls (k_n)", from_j);
  if (!from_j) ps.markers = marks;
  ps.series = {p, p_down};
  plot("p_plot", main_height, ps);
  note("p_plot");
  plot_titles_.push_back(ps.y.label);

  // The contact forces now: P(f / <f>), log-linear (its exponential tail is the
  // classic signature of a jammed packing).
  const Snapshot& snap = frame_->snapshot;
  if (!snap.contacts.empty()) {
    double mean = 0;
    for (const SnapshotContact& c : snap.contacts) mean += std::abs(c.force);
    mean /= static_cast<double>(snap.contacts.size());
    const int bins = 24;
    const double top = 6.0;
    std::vector<double> edges(bins + 1), heights(bins, 0.0);
    for (int k = 0; k <= bins; ++k) edges[k] = top * k / bins;
    if (mean > 0)
      for (const SnapshotContact& c : snap.contacts) {
        const int k = static_cast<int>(std::abs(c.force) / mean / top * bins);
        if (k >= 0 && k < bins) heights[k] += 1.0;
      }
    for (double& h : heights) h /= static_cast<double>(snap.contacts.size()) * (top / bins);
    cell();
    render::PlotSpec fs = plot_spec("f / <f>", "P(f / <f>), contacts now");
    fs.y.log = true;
    fs.x.lo = edges.front(), fs.x.hi = edges.back();
    fs.empty_note = "no contacts yet";
    render::PlotSeries bars;
    bars.kind = render::PlotSeries::Kind::Bars;
    bars.colour = plot_colour(IM_COL32(200, 160, 255, 255));
    bars.bar_width = top / bins;
    for (int k = 0; k < bins; ++k) bars.x.push_back(0.5 * (edges[k] + edges[k + 1])), bars.y.push_back(heights[k]);
    fs.series = {bars};
    plot("f_plot", small_height, fs);
  }

  render::PlotSeries ke = sweep_series("mean E_k per grain", IM_COL32(230, 230, 120, 255));
  for (const auto& [t, e] : st->kinetic_history) ke.x.push_back(t), ke.y.push_back(e);
  cell();
  render::PlotSpec ks = plot_spec("time (t0)", "mean E_k per grain (k_n x0^2)");
  ks.y.log = true;
  ks.h_line = render::PlotHLine{st->settings.protocol.relaxation_threshold, "relaxation threshold"};
  ks.series = {ke};
  plot("ke_plot", small_height, ks);
  note("ke_plot");
  cell();
  render::PlotSpec ls = plot_spec("nu (packing fraction)", "ledger residual (k_n x0^2)");
  ls.series = {residual};
  plot("ledger_plot", std::min(70.0f, small_height), ls);
  if (table) ImGui::EndTable();
}

// The plots' markers, each naming its estimate (#30 item 8: an unnamed nu_c
// moved 0.8450, 0.8442, 0.8448 as the pressure fit took more states, and the
// lesson's note said 0.850). nu_c is the sweep's (nu_c.hpp: the onset bracket's
// midpoint, with the pressure fit once it has states); nu_J the bisection's
// (Find nu_J, or the lesson's edge of rigidity), the number the lesson's note says.
std::vector<render::PlotMarker> GuiApp::nu_markers(bool with_nu_c) const {
  std::vector<render::PlotMarker> marks;
  const LiveStatus* st = status();
  if (!st) return marks;
  if (with_nu_c && st->rows.size() >= 2) {
    const NuCEstimate est = estimate_nu_c(st->rows, NuCOptions{st->settings.box.boundary == Boundary::Periodic});
    if (est.found) {
      const char* how = est.z_found && est.p_found ? "onset + P fit" : est.z_found ? "onset" : "P fit";
      marks.push_back({est.nu_c, fmt::format("nu_c {:.4f} ({})", est.nu_c, how), {240, 200, 60}});
    }
  }
  if (!std::isnan(st->jam.nu_j))
    marks.push_back({st->jam.nu_j, fmt::format("nu_J {:.4f} (bisection)", st->jam.nu_j), {120, 220, 255}});
  return marks;
}

// Every recorded state with every column of the results CSV: the one field table
// (measurement.hpp) that the CSV and the checkpoint read, so nothing is left out.
void GuiApp::section_results() {
  results_columns_ = 0;
  const LiveStatus* st = status();
  const bool open = ImGui::CollapsingHeader("Results");
  note("results_header");
  // Opened: the table comes into view at its first row, so no one wheels the
  // panel to find it (#30 item 14: it opened below the fold, and a wheel over
  // the table scrolls the table, not the panel, down to its last row).
  const bool opened = open && !results_open_;
  results_open_ = open;
  if (!open || !st) return;
  const std::vector<MeasurementField>& fields = measurement_fields();
  ImGui::Text("%zu rows (the results CSV's columns; scroll sideways)", st->rows.size());
  const ImGuiTableFlags flags = ImGuiTableFlags_ScrollX | ImGuiTableFlags_ScrollY | ImGuiTableFlags_RowBg |
                                ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingFixedFit;
  if (!ImGui::BeginTable("results", static_cast<int>(fields.size()), flags,
                         {0, 10.0f * ImGui::GetTextLineHeightWithSpacing()})) {
    if (opened) ImGui::SetScrollHereY(1.0f);  // below the fold, so not drawn: bring it up
    return;
  }
  ImGui::TableSetupScrollFreeze(2, 1);  // index and grid_index stay in view
  for (const MeasurementField& f : fields) ImGui::TableSetupColumn(f.name);
  ImGui::TableHeadersRow();
  if (opened) ImGui::SetScrollY(0.0f);  // the table's own scroll: its first rows
  results_scroll_ = {ImGui::GetScrollY(), ImGui::GetScrollMaxY()};
  ImGuiListClipper clipper;
  clipper.Begin(static_cast<int>(st->rows.size()));
  while (clipper.Step())
    for (int r = clipper.DisplayStart; r < clipper.DisplayEnd; ++r) {
      ImGui::TableNextRow();
      for (const MeasurementField& f : fields) {
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(field_text(f, st->rows[static_cast<std::size_t>(r)], 6).c_str());
      }
    }
  ImGui::EndTable();
  note("results");
  if (opened) ImGui::SetScrollHereY(1.0f);  // the panel's: the table's bottom at the panel's
  results_columns_ = static_cast<int>(fields.size());
}

namespace {

// The measured real-time factor, and what it means: during FIRE the clock is
// the minimiser's (its adaptive step, up to dt_max_factor x dt), not physical
// time, though the pace holds on it (simulation_thread.hpp); a machine too busy
// for the factor asked says so.
std::string real_time_text(const LiveStatus& st) {
  const double got = st.real_time_factor, asked = st.target_real_time_factor;
  std::string t = fmt::format("real-time x{:.3g}", got);
  if (asked > 0 && got > 0 && got < 0.8 * asked) t += fmt::format(" of x{:.3g} (busy)", asked);
  if (st.phase == "FIRE" && got > 0) t += " (FIRE's clock)";
  return t;
}

}  // namespace

void GuiApp::draw_status_bar() {
  const Rect& r = regions_.status;
  ImGui::SetNextWindowPos({r.x, r.y}, ImGuiCond_Always);
  ImGui::SetNextWindowSize({r.w, r.h}, ImGuiCond_Always);
  ImGui::Begin("status", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoBringToFrontOnFocus);
  const LiveStatus* st = status();
  if (!st) {
    ImGui::Text("starting...");
    ImGui::End();
    return;
  }
  const Snapshot& s = frame_->snapshot;
  const Watch watch = lesson_on_ ? lesson_.chapter().watch : Watch::Z;
  // In order of importance; an item that no longer fits the bar's width goes on
  // the next line while the group has one (a compact window's bar has three:
  // two for these, one for the last state), else it and the rest are left out.
  const float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
  bool first = true, full = false;
  int lines_left = regions_.status_lines - 2;  // beyond the group's first
  status_items_.clear();
  auto item = [&](bool watched, const char* text) {
    if (full) return;
    const float w = ImGui::CalcTextSize(text).x;
    if (!first) {
      if (ImGui::GetItemRectMax().x + 18 + w <= right) ImGui::SameLine(0, 18);
      else if (lines_left > 0) --lines_left;
      else return void(full = true);
    }
    first = false;
    status_items_.emplace_back(text);
    if (lesson_on_ && watched) ImGui::TextColored(kWatch, "%s", text);
    else ImGui::TextUnformatted(text);
  };
  // A pull runs plain MD while the sweep waits: never "paused, 0 steps/s" then.
  item(false, st->done && !st->pulling  ? "finished"
              : st->pulling              ? "pulling a grain: MD runs while held"
              : st->pace_hold_left > 0   ? "holding this state (lesson pace)"
              : shown_running()          ? "running"
                                         : "paused");
  item(false, fmt::format("nu {:.4f}", st->nu).c_str());
  item(watch == Watch::Z, fmt::format("Z {:.3f}", s.z).c_str());
  item(watch == Watch::ZRattlerFree, fmt::format("Z rattler-free {:.3f}", s.z_rattler_free).c_str());
  item(watch == Watch::Pressure, fmt::format("P {:.3g}", s.pressure).c_str());
  if (const LiveMechanics* m = mechanics(); m && m->ok) {  // the shear stiffness of the last state measured
    const ElasticModuli& e = m->mechanics.moduli;
    const bool periodic = e.periodic;
    const double g = e.backbone == 0 ? 0.0 : periodic ? e.shear_simple : e.wall_shear_stiffness;
    item(watch == Watch::Shear, fmt::format("{} {:.3g}{}", periodic ? "G" : "wall shear", g,
                                            mechanics_stale() ? " (stale)" : "").c_str());
  }
  item(false, (st->phase + (st->direction < 0 ? " (decompressing)" : "")).c_str());
  item(false, fmt::format("{:.0f} fps", fps_).c_str());
  item(false, fmt::format("{:.3g} steps/s", st->steps_per_second).c_str());
  item(false, real_time_text(*st).c_str());
  // The certificate of the state on screen: at the lesson's edge of rigidity the
  // finder's state at nu_J, not the sweep's last row (on the teaching scene that
  // row said isostatic excess +272 under a packing drawn a few contacts above).
  if (st->edge.shown || !st->rows.empty()) {
    const Measurement& m = st->edge.shown ? st->edge.at : st->rows.back();
    ImGui::PushStyleColor(ImGuiCol_Text, m.at_rest ? ImVec4(0.75f, 0.75f, 0.8f, 1) : kRed);
    first = true, full = false, lines_left = 0;
    item(false, ((st->edge.shown ? "edge of rigidity " : "last state ") + certificate_line(m)).c_str());
    ImGui::PopStyleColor();
  } else {
    ImGui::TextDisabled("no state at rest recorded yet (%s)", st->phase.c_str());
  }
  if (selected_) {
    item(false, fmt::format("| contact {}-{}: force {:.5g} k_n x0", selected_->i, selected_->j, selected_->force).c_str());
  }
  ImGui::End();
}

}  // namespace granular::gui

namespace granular::gui {

// An ensemble's folder (granular ensemble --out DIR): its summary and plots in a
// window over the drawing (ensemble_view.hpp).
void GuiApp::section_ensemble() {
  const bool open = ImGui::CollapsingHeader("Ensemble");
  note("ensemble_header");
  if (!open) return;
  ImGui::InputText("folder##ensemble", &ensemble_dir_);
  note("ensemble_folder");
  if (ImGui::Button("Open ensemble")) open_ensemble(ensemble_dir_);
  note("ensemble_open");
  if (ensemble_.is_open()) {
    ImGui::SameLine();
    if (ImGui::Button("Close ensemble")) ensemble_.close();
    note("ensemble_close");
  }
  ImGui::TextDisabled("the --out folder of granular ensemble");
}

}  // namespace granular::gui
