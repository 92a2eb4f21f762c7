#include "gui/controls.hpp"

#include <fmt/format.h>

#include <imgui.h>
#include <imgui_internal.h>  // TempInputIsActive: a slider being typed into

#include <algorithm>
#include <cmath>

namespace granular::gui {

bool log_slider(const char* label, double* value, double lo, double hi, const std::string& text) {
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

void LiveControls::draw(const std::vector<LiveValue>& values, const Send& send, const Note& note) {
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
    if (p.kind == LiveKind::Log)
      log_slider(p.label, &value, lo, hi, fmt::format("{:.4g} {}", value, p.unit));
    else
      ImGui::SliderScalar(p.label, ImGuiDataType_Double, &value, &lo, &hi, format.c_str(), ImGuiSliderFlags_NoRoundToFormat);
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
