// The Mechanics section and the modes drawn on the grains (app.hpp).
//
// Design note. The numbers come from the engine's worker (live_mechanics.hpp)
// through the frame, as a shared immutable result; nothing here computes
// physics. A result belongs to one state at rest (its step): when the state on
// screen is another (the sweep moved on, a poke, a step), the numbers are marked
// stale and no mode is drawn, since a mode of one state drawn on another says
// nothing. The arrows and the animation are drawing only: the grains drawn at
// x + A sin(phase) e, the simulation untouched. Arrows are scaled in pixels, the
// longest a few grain diameters whatever the zoom or the window, so the soft
// modes' extent (many grains moving, or a few) reads at 800 x 600 as at 2560.
#include <imgui.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "gui/app.hpp"
#include "gui/plots.hpp"

namespace granular::gui {
namespace {

const ImVec4 kRed{1.0f, 0.45f, 0.4f, 1.0f};
const ImVec4 kWatch{1.0f, 0.85f, 0.3f, 1.0f};
const ImVec4 kStale{0.95f, 0.65f, 0.3f, 1.0f};
constexpr ImU32 kArrow = IM_COL32(255, 90, 200, 240);  // magenta: in no colour map, on no grain
constexpr double kAnimationPeriod = 1.6;  // seconds of the window's clock per oscillation, whatever omega

std::string number(double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : std::string("-"); }

}  // namespace

const LiveMechanics* GuiApp::mechanics() const { return mechanics_latest_.get(); }

// The newest result: the worker's own pointer, which does not wait for the next
// snapshot (a slow drawing asks for one only every so often: 0.2 to 0.5 s of the
// latency on a loaded machine went there), or the frame's if that is newer. A
// reset clears the worker's at once, and the frames after it carry none.
void GuiApp::take_mechanics() {
  std::shared_ptr<const LiveMechanics> direct = sim_->mechanics_latest();
  const LiveStatus* st = status();
  const std::shared_ptr<const LiveMechanics> framed = st ? st->mechanics.latest : nullptr;
  mechanics_latest_ = framed && (!direct || framed->of.serial > direct->of.serial) ? framed : direct;
}

// The state on screen has moved on since the one measured. A drawing that lags
// behind the numbers (its snapshot older than the state measured) is not stale,
// though no mode is drawn on it until it catches up.
bool GuiApp::mechanics_stale() const {
  const LiveMechanics* m = mechanics();
  // Another step count is another state (the lesson's edge of rigidity counts on
  // from the sweep's steps, and the sweep resumes below it).
  return m && frame_ && frame_->snapshot.step != m->of.step;
}

void GuiApp::mechanics_wanted(bool on) {
  if (mechanics_sent_ && *mechanics_sent_ == on) return;
  sim_->post(command::MeasureAtRest{on, kModes});
  mechanics_sent_ = on;
}

bool GuiApp::mode_shown() const {
  const LiveMechanics* m = mechanics();
  if (!m || !m->ok || !frame_ || frame_->snapshot.step != m->of.step || !(mode_arrows_ || animate_)) return false;
  const Spectrum& sp = m->mechanics.modes;
  return mode_ >= 0 && mode_ < sp.displacements.cols() && sp.displacements.rows() == 2 * static_cast<long>(sp.grains.size());
}

double GuiApp::animation_phase() const {
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - animate_since_).count();
  return 2.0 * std::numbers::pi * std::fmod(t / kAnimationPeriod, 1.0);
}

// The grains moved along the mode: the largest moving grain by half a mean
// radius at the oscillation's peak; contacts follow their ends.
void GuiApp::animate_snapshot(const Snapshot& in, Snapshot& out) const {
  out = in;
  const Spectrum& sp = mechanics()->mechanics.modes;
  const auto u = sp.displacements.col(mode_);
  double umax = 0, mean_r = 0;
  for (Eigen::Index k = 0; k + 1 < u.size(); k += 2) umax = std::max(umax, std::hypot(u[k], u[k + 1]));
  for (int i = 0; i < in.n_free; ++i) mean_r += in.radius[i];
  mean_r = in.n_free > 0 ? mean_r / in.n_free : 0.5;
  if (!(umax > 0)) return;
  const double a = 0.5 * mean_r / umax * std::sin(animation_phase());
  std::vector<float> dx(in.x.size(), 0.0f), dy(in.x.size(), 0.0f);
  for (std::size_t slot = 0; slot < sp.grains.size(); ++slot) {
    const int g = sp.grains[slot];
    if (g < 0 || g >= static_cast<int>(in.x.size())) continue;
    dx[g] = static_cast<float>(a * u[2 * static_cast<Eigen::Index>(slot)]);
    dy[g] = static_cast<float>(a * u[2 * static_cast<Eigen::Index>(slot) + 1]);
    out.x[g] += dx[g], out.y[g] += dy[g];
  }
  for (SnapshotContact& c : out.contacts) {
    c.xi += dx[c.i], c.yi += dy[c.i];
    if (c.j >= 0 && c.j < static_cast<int>(dx.size())) c.xj += dx[c.j], c.yj += dy[c.j];
  }
}

// Over the drawing, under every window (the background list): an arrow per
// backbone grain along its displacement in the mode, none on rattlers.
void GuiApp::draw_mode_arrows() {
  arrows_drawn_ = 0;
  arrow_max_px_ = 0;
  if (!frame_ || !mode_arrows_ || !mode_shown()) return;
  const Snapshot& s = frame_->snapshot;
  const Spectrum& sp = mechanics()->mechanics.modes;
  const auto u = sp.displacements.col(mode_);
  const render::View v = current_view();
  const double k = fb_scale();
  const Rect& r = regions_.drawing;
  const double px_per_unit = v.scale / k;  // ImGui pixels per world unit
  double umax = 0, mean_r = 0;
  for (Eigen::Index q = 0; q + 1 < u.size(); q += 2) umax = std::max(umax, std::hypot(u[q], u[q + 1]));
  for (int i = 0; i < s.n_free; ++i) mean_r += s.radius[i];
  mean_r = s.n_free > 0 ? mean_r / s.n_free : 0.5;
  if (!(umax > 0)) return;
  // The longest arrow: a grain diameter and a half, within a sixth of the
  // drawing, and never under 12 pixels (times the content scale) however far
  // zoomed out; lines thinner with smaller grains, so a crowded packing reads as
  // a field of arrows and not as a hatch.
  const double scale = regions_.scale, diameter = 2.0 * mean_r * px_per_unit;
  const double longest = std::clamp(1.5 * diameter, 12.0 * scale, std::max(12.0 * scale, std::min(r.w, r.h) / 6.0));
  arrow_max_px_ = longest;
  const double a = animate_ ? 0.5 * mean_r / umax * std::sin(animation_phase()) : 0.0;
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  // Inside the cell (walls included), as the grains are: not over the colour bar.
  const double cy0 = s.periodic_y ? 0.0 : s.y_bottom - s.wall_radius, cy1 = s.periodic_y ? s.height : s.y_top + s.wall_radius;
  const auto c0 = v.to_pixel(0.0, cy0), c1 = v.to_pixel(s.width, cy1);
  const ImVec2 clip0(std::max(r.x, static_cast<float>(r.x + c0[0] / k)), std::max(r.y, static_cast<float>(r.y + r.h - c1[1] / k)));
  const ImVec2 clip1(std::min(r.x + r.w, static_cast<float>(r.x + c1[0] / k)),
                     std::min(r.y + r.h, static_cast<float>(r.y + r.h - c0[1] / k)));
  dl->PushClipRect(clip0, clip1, true);
  const float thick = static_cast<float>(std::clamp(0.12 * diameter, 1.0, 1.8) * scale);
  for (std::size_t slot = 0; slot < sp.grains.size(); ++slot) {
    const int g = sp.grains[slot];
    if (g < 0 || g >= s.n_free) continue;
    const double ux = u[2 * static_cast<Eigen::Index>(slot)], uy = u[2 * static_cast<Eigen::Index>(slot) + 1];
    const double len = std::hypot(ux, uy) / umax * longest;
    if (len < 1.5) continue;  // a grain that hardly moves in this mode: no arrow
    const auto p = v.to_pixel(s.x[g] + a * ux, s.y[g] + a * uy);
    const ImVec2 from(static_cast<float>(r.x + p[0] / k), static_cast<float>(r.y + r.h - p[1] / k));
    const double ex = ux / std::hypot(ux, uy), ey = -uy / std::hypot(ux, uy);  // screen y is down
    const ImVec2 to(from.x + static_cast<float>(ex * len), from.y + static_cast<float>(ey * len));
    const float head = static_cast<float>(std::min(0.4 * len, std::max(3.0, 0.4 * diameter) * scale));
    const ImVec2 base(to.x - static_cast<float>(ex) * head, to.y - static_cast<float>(ey) * head);
    dl->AddLine(from, base, kArrow, thick);
    const ImVec2 side(static_cast<float>(-ey) * 0.55f * head, static_cast<float>(ex) * 0.55f * head);
    dl->AddTriangleFilled(to, {base.x + side.x, base.y + side.y}, {base.x - side.x, base.y - side.y}, kArrow);
    ++arrows_drawn_;
  }
  dl->PopClipRect();
}

void GuiApp::section_mechanics() {
  const LiveStatus* st = status();
  // Chapter 4 is about these numbers: it opens the section once, as it begins.
  const bool chapter4 = lesson_on_ && lesson_.chapter().number == 4;
  if (chapter4 && !lesson_opened_mechanics_) ImGui::SetNextItemOpen(true, ImGuiCond_Always);
  lesson_opened_mechanics_ = chapter4;
  const bool open = ImGui::CollapsingHeader("Mechanics");
  note("mechanics_header");
  mechanics_open_ = open;
  // Measured while someone looks: the section open, or the lesson on (its
  // rigidity note and chapter 4 read them).
  mechanics_wanted(open || lesson_on_);
  if (!open || !st) return;
  const MechanicsStatus& ms = st->mechanics;
  const LiveMechanics* m = mechanics();
  const bool periodic = st->settings.box.boundary == Boundary::Periodic;
  const bool watch = lesson_on_ && lesson_.chapter().watch == Watch::Shear;
  ImGui::PushTextWrapPos(0);
  if (ms.measuring && (!m || m->of.serial < ms.pending.serial))
    ImGui::TextColored(kWatch, "computing... (the state at nu = %.4f%s)", ms.pending.nu,
                       ms.waiting > 1 ? fmt::format(", {} waiting", ms.waiting - 1).c_str() : "");
  else if (!m)
    ImGui::TextDisabled("No state measured yet: each state is measured as it comes to rest (or press Measure when "
                        "paused at rest).");
  note("mechanics_state");
  if (m && !m->ok) {
    ImGui::PushStyleColor(ImGuiCol_Text, kRed);
    ImGui::TextWrapped("Not measured (nu = %.4f): %s", m->of.nu, m->error.c_str());
    ImGui::PopStyleColor();
  }
  if (m && m->ok) {
    const Mechanics& mech = m->mechanics;
    const ElasticModuli& e = mech.moduli;
    ImGui::Text("State at rest at nu = %.4f%s, measured in %.2f s", m->of.nu, m->of.direction < 0 ? " (decompressing)" : "",
                m->seconds);
    if (mechanics_stale())
      ImGui::TextColored(kStale, "stale: the state on screen has moved on since (step %lld, now %lld)", m->of.step,
                         frame_->snapshot.step);
    auto value = [&](const char* name, double v, const char* unit, bool watched) {
      const std::string text = fmt::format("{} = {} {}", name, number(v), unit);
      if (watched) ImGui::TextColored(kWatch, "%s", text.c_str());
      else ImGui::TextUnformatted(text.c_str());
    };
    if (periodic) {
      value("B", e.bulk, "k_n (bulk modulus)", false);
      value("G_simple", e.shear_simple, "k_n (shear modulus, x += g y)", watch);
      value("G_pure", e.shear_pure, "k_n (shear modulus, pure shear)", watch);
    } else {
      value("normal stiffness", e.wall_normal_stiffness, "k_n per unit length (top wall, pushed down)", false);
      value("shear stiffness", e.wall_shear_stiffness, "k_n per unit length (top wall, pushed sideways)", watch);
    }
    note("mechanics_numbers");
    ImGui::Text("backbone %d of %d grains (%d rattlers: no arrows)", e.backbone, e.grains, e.grains - e.backbone);
    ImGui::Text("lowest omega^2 = %s (k_n / m), negative modes %lld", number(mech.lowest_eigenvalue).c_str(),
                mech.negative_modes);
    if (!mech.note.empty()) {
      ImGui::PushStyleColor(ImGuiCol_Text, mech.negative_modes > 0 || e.singular ? kRed : kStale);
      ImGui::TextWrapped("%s", mech.note.c_str());
      ImGui::PopStyleColor();
    }
    mechanics_drawn_serial_ = m->of.serial;
  }
  if (ImGui::Button("Measure the state now")) sim_->post(command::MeasureNow{});
  note("mechanics_measure");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("The state on screen, if it is at rest (a finished sweep, the lesson's pause, a paused\nstate "
                      "that certifies at rest); states the sweep records are measured by themselves.");
  if (!ms.refused.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextWrapped("%s", ms.refused.c_str());
    ImGui::PopStyleColor();
  }

  // The modes.
  const int count = m && m->ok ? static_cast<int>(m->mechanics.modes.eigenvalues.size()) : 0;
  ImGui::Checkbox("mode arrows", &mode_arrows_);
  note("mode_arrows");
  ImGui::SameLine();
  if (ImGui::Checkbox("animate", &animate_) && animate_) animate_since_ = std::chrono::steady_clock::now();
  note("mode_animate");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("The grains drawn at x + A sin(phase) e along the mode, one cycle per %.1f s\n(drawing only: "
                      "the simulation is not touched)", kAnimationPeriod);
  int shown = std::clamp(mode_, 0, std::max(0, count - 1));
  ImGui::SetNextItemWidth(-ImGui::CalcTextSize("mode").x - ImGui::GetStyle().ItemInnerSpacing.x);
  if (ImGui::SliderInt("mode", &shown, 0, std::max(0, count - 1), count > 0 ? "%d (0: lowest)" : "none",
                       ImGuiSliderFlags_AlwaysClamp))
    mode_ = shown;
  note("mode_slider");
  if (count > 0) {
    mode_ = std::clamp(mode_, 0, count - 1);
    const Spectrum& sp = m->mechanics.modes;
    const double pr = sp.participation[mode_];
    ImGui::Text("mode %d: omega^2 = %.4g, omega = %.4g / t0", mode_, sp.eigenvalues[mode_], sp.omega(mode_));
    ImGui::TextWrapped("participation %.3f: about %.0f of the %zu backbone grains move (1: all alike; ~1/N': a few)",
                       pr, pr * static_cast<double>(sp.grains.size()), sp.grains.size());
    if (!mode_shown() && (mode_arrows_ || animate_))
      ImGui::TextDisabled(mechanics_stale() ? "the mode is not drawn: it belongs to the state measured, not to this one"
                                            : "the mode is drawn once the drawing shows the state measured");
    render::PlotSeries part = sweep_series("participation", IM_COL32(90, 230, 255, 255));
    for (int q = 0; q < count; ++q) part.x.push_back(q), part.y.push_back(sp.participation[q]);
    render::PlotSpec ps;
    ps.x.label = "mode (0: lowest omega)";
    ps.y.label = "participation ratio of each mode";
    ps.series = {part};
    plot("mode_participation", 60, ps);
    note("mode_participation");
    plot_titles_.push_back(ps.y.label);
  }

  shear_plot("shear_plot", 90);
  ImGui::PopTextWrapPos();
}

// G (or the wall's shear stiffness) of each state measured against nu: rigid
// means G > 0. The lesson's chapter 4 draws it too, under its text.
void GuiApp::shear_plot(const char* id, float height) {
  const LiveStatus* st = status();
  if (!st) return;
  const MechanicsStatus& ms = st->mechanics;
  const bool periodic = st->settings.box.boundary == Boundary::Periodic;
  const bool watch = lesson_on_ && lesson_.chapter().watch == Watch::Shear;
  render::PlotSeries up = sweep_series(periodic ? "G_simple" : "shear stiffness", IM_COL32(255, 150, 120, 255));
  render::PlotSeries up_pure = sweep_series("G_pure", IM_COL32(200, 140, 255, 255));
  // Decompressing is what chapter 4 watches: its own colour, joined, highlighted then.
  render::PlotSeries down = sweep_series("decompressing", watch ? IM_COL32(255, 220, 80, 255) : IM_COL32(120, 200, 255, 255));
  for (const MechanicsPoint& p : ms.history) {
    const double g = p.backbone == 0 ? 0.0 : periodic ? p.shear_simple : p.wall_shear;  // no backbone: 0 by definition
    if (p.direction > 0) {
      up.x.push_back(p.nu), up.y.push_back(g);
      if (periodic) up_pure.x.push_back(p.nu), up_pure.y.push_back(p.backbone == 0 ? 0.0 : p.shear_pure);
    } else {
      down.x.push_back(p.nu), down.y.push_back(g);
    }
  }
  render::PlotSpec gs;
  gs.x.label = "nu (packing fraction)";
  gs.y.label = periodic ? "G, shear modulus (k_n)" : "wall shear stiffness (k_n / length)";
  gs.empty_note = "no data yet";
  gs.h_line = render::PlotHLine{0.0, "0: not rigid", true};  // at the right: the loose states sit on the line at the left
  gs.x_span = std::make_pair(st->settings.protocol.nu_start, st->settings.protocol.nu_end);
  gs.markers = nu_markers(false);
  gs.series = periodic ? std::vector<render::PlotSeries>{up, up_pure, down} : std::vector<render::PlotSeries>{up, down};
  plot(id, height, gs);
  note(id);
  plot_titles_.push_back(gs.y.label);
}

// Called after the frame is on screen: the first frame showing a state's numbers
// gives that state's latency from coming to rest.
void GuiApp::after_swap() {
  if (!mechanics_open_ || mechanics_drawn_serial_ == mechanics_shown_serial_) return;
  mechanics_shown_serial_ = mechanics_drawn_serial_;
  if (const LiveMechanics* m = mechanics(); m && m->of.serial == mechanics_shown_serial_) {
    const double now = steady_seconds();
    mechanics_latencies_.push_back({m->of.nu, now - m->of.rest_clock, m->seconds, m->start_clock - m->of.rest_clock,
                                    now - m->done_clock, m->ok ? m->mechanics.moduli.backbone : 0});
    if (mechanics_latencies_.size() > 200) mechanics_latencies_.erase(mechanics_latencies_.begin());
  }
}

}  // namespace granular::gui
