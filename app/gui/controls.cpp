#include "gui/controls.hpp"

#include <fmt/format.h>

#include <imgui.h>

#include <algorithm>

namespace granular::gui {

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
    ImGuiSliderFlags flags = ImGuiSliderFlags_NoRoundToFormat;
    if (p.kind == LiveKind::Log) flags |= ImGuiSliderFlags_Logarithmic;
    ImGui::SliderScalar(p.label, ImGuiDataType_Double, &value, &lo, &hi, format.c_str(), flags);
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
