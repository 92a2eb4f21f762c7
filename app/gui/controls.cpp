#include "gui/controls.hpp"

#include <fmt/format.h>

#include <imgui.h>
#include <imgui_internal.h>  // TempInputIsActive: a slider being typed into

#include <algorithm>
#include <cmath>
#include <map>

namespace granular::gui {
namespace {

// What ImGui's input box of a float slider keeps (ImGuiInputTextFlags_CharsScientific).
bool number_char(unsigned c) {
  return (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == '*' || c == '/' || c == 'e' || c == 'E';
}

struct Typing {
  std::string typed;
  bool dropped = false;
};
std::map<ImGuiID, Typing>& typing() {
  static std::map<ImGuiID, Typing> t;  // per slider being typed into; one at a time in practice
  return t;
}

}  // namespace

void watch_typing(const char* label) {
  const ImGuiID id = ImGui::GetID(label);
  if (!ImGui::TempInputIsActive(id)) return;
  // This frame's characters, before the input box takes them (it empties the queue).
  Typing& t = typing()[id];
  for (ImWchar c : ImGui::GetIO().InputQueueCharacters) {
    t.typed += c < 0x80 ? static_cast<char>(c) : '?';
    t.dropped = t.dropped || !number_char(c);
  }
}

std::string typed_refusal(const char* label) {
  const ImGuiID id = ImGui::GetID(label);
  auto& all = typing();
  if (ImGui::TempInputIsActive(id)) return {};
  const auto it = all.find(id);
  if (it == all.end()) return {};
  const Typing t = it->second;
  all.erase(it);
  return t.dropped ? t.typed : std::string();
}

std::string refusal_text(const std::string& control, const std::string& typed, double lo, double hi,
                         const std::string& unit) {
  return fmt::format("{}: \"{}\" is not a number, and nothing was changed: its box keeps only a number's "
                     "characters (digits, '.', 'e', '-', as in 0.005 or 5e-3). It takes {:.4g} to {:.4g}{}{}: "
                     "Ctrl+click, type a number, Enter.",
                     control, typed, lo, hi, unit.empty() ? "" : " ", unit);
}

namespace {

bool log_slider_drawn(const char* label, double* value, double lo, double hi, const std::string& text) {
  if (!(lo > 0.0 && hi > lo))
    return ImGui::SliderScalar(label, ImGuiDataType_Double, value, &lo, &hi, "%.4g", ImGuiSliderFlags_NoRoundToFormat);
  // Typing: the input box parses into what the slider holds, so it holds the value.
  if (ImGui::TempInputIsActive(ImGui::GetID(label)))
    return ImGui::SliderScalar(label, ImGuiDataType_Double, value, &lo, &hi, "%.6g", ImGuiSliderFlags_NoRoundToFormat);
  const double a = std::log10(lo), b = std::log10(hi);
  double t = *value > 0.0 ? std::clamp(std::log10(*value), a, b) : a;
  // The text as the format, every '%' doubled: ImGui prints it as it is.
  std::string shown;
  for (char c : text) shown += c == '%' ? std::string("%%") : std::string(1, c);
  if (!ImGui::SliderScalar(label, ImGuiDataType_Double, &t, &a, &b, shown.c_str(), ImGuiSliderFlags_NoRoundToFormat))
    return false;
  *value = t <= a ? lo : t >= b ? hi : std::pow(10.0, t);  // the ends exactly, not 10^log10
  return true;
}

}  // namespace

bool log_slider(const char* label, double* value, double lo, double hi, const std::string& text,
                std::string* refused) {
  const double before = *value;
  watch_typing(label);
  const bool changed = log_slider_drawn(label, value, lo, hi, text);
  const std::string dropped = typed_refusal(label);
  if (refused) *refused = dropped;
  if (dropped.empty()) return changed;
  *value = before;  // what the box was left holding is not what was typed
  return false;
}

void LiveControls::draw(const std::vector<LiveValue>& values, const Send& send, const Note& note,
                        const Refuse& refuse) {
  for (const LiveValue& v : values) {
    const LiveParameter& p = *v.parameter;
    ImGui::PushID(p.key);
    if (p.kind == LiveKind::Toggle) {
      bool on = v.value != 0.0;
      if (ImGui::Checkbox(p.label, &on)) send(p.key, on ? 1.0 : 0.0);
      if (note) note(p.key);
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s\n(%s)", p.help, p.key);
      ImGui::PopID();
      continue;
    }
    auto it = editing_.find(p.key);
    double value = it != editing_.end() ? it->second : v.value;
    const double lo = std::min(v.lo, v.hi), hi = std::max(v.lo, v.hi);
    const std::string format = fmt::format("%.4g {}", p.unit);  // ImGui's printf format
    ImGui::SetNextItemWidth(-ImGui::CalcTextSize("relaxation threshold").x - ImGui::GetStyle().ItemInnerSpacing.x);
    const ImVec2 at = ImGui::GetCursorScreenPos();
    frames_[p.key] = {at.x, at.y, ImGui::CalcItemWidth(), ImGui::GetFrameHeight()};
    std::string dropped;
    if (p.kind == LiveKind::Log) {
      log_slider(p.label, &value, lo, hi, fmt::format("{:.4g} {}", value, p.unit), &dropped);
    } else {
      watch_typing(p.label);
      ImGui::SliderScalar(p.label, ImGuiDataType_Double, &value, &lo, &hi, format.c_str(), ImGuiSliderFlags_NoRoundToFormat);
      dropped = typed_refusal(p.label);
    }
    if (!dropped.empty()) {  // not applied: the box held what was left of it
      editing_.erase(p.key);
      if (refuse) refuse(refusal_text(fmt::format("{} ({})", p.label, p.key), dropped, lo, hi, p.unit));
      if (note) note(p.key);
      ImGui::PopID();
      continue;
    }
    if (note) note(p.key);
    if (ImGui::IsItemActive()) editing_[p.key] = value;
    if (ImGui::IsItemDeactivatedAfterEdit()) {
      send(p.key, value);  // on release or Enter: never a half-typed number
      editing_.erase(p.key);
    } else if (!ImGui::IsItemActive()) {
      editing_.erase(p.key);
    }
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("%s\n%s; allowed now %.4g to %.4g %s.\nCtrl+click to type a value, Enter to apply.", p.help,
                        p.key, lo, hi, p.unit);
    ImGui::PopID();
  }
}

}  // namespace granular::gui
