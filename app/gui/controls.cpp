#include "gui/controls.hpp"

#include <fmt/format.h>

#include <imgui.h>
#include <imgui_internal.h>  // TempInputIsActive: a slider being typed into

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <map>

namespace granular::gui {

std::map<std::string, SliderPlace>& slider_places() {
  static std::map<std::string, SliderPlace> places;
  return places;
}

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

// The label as shown: what precedes "##" (ImGui's hidden part).
std::string visible(const char* label) {
  const std::string l(label);
  const auto cut = l.find("##");
  return cut == std::string::npos ? l : l.substr(0, cut);
}

std::string escaped(const std::string& text) {  // as a format: ImGui prints it as it is
  std::string shown;
  for (char c : text) shown += c == '%' ? std::string("%%") : std::string(1, c);
  return shown;
}

// ImGui's slider with its own text drawn transparent (its value text and its label
// share one colour), then the number beside the grab and the label where ImGui
// puts it. The grab's place is ImGui's (SliderBehaviorT: 2 px padding, a grab
// GrabMinSize wide for a float, its left edge at the fraction of the rest).
bool slider_beside(const char* label, double* data, const double* lo, const double* hi, const std::string& format,
                   const std::string& text, const std::string& short_text) {
  const float w = ImGui::CalcItemWidth();
  const ImVec2 at = ImGui::GetCursorScreenPos();
  ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(0, 0, 0, 0));
  const bool changed =
      ImGui::SliderScalar(label, ImGuiDataType_Double, data, lo, hi, format.c_str(), ImGuiSliderFlags_NoRoundToFormat);
  ImGui::PopStyleColor();
  const ImGuiStyle& st = ImGui::GetStyle();
  const float fh = ImGui::GetFrameHeight(), pad = 2.0f;
  const float gw = std::min(st.GrabMinSize, std::max(0.0f, w - 2 * pad));
  const double span = *hi - *lo;
  const float f = span > 0 ? static_cast<float>(std::clamp((*data - *lo) / span, 0.0, 1.0)) : 0.0f;
  const float gx = at.x + pad + f * std::max(0.0f, w - 2 * pad - gw);
  const float gap = st.ItemInnerSpacing.x;
  const float l0 = at.x + st.FramePadding.x, l1 = gx - gap, r0 = gx + gw + gap, r1 = at.x + w - st.FramePadding.x;
  const bool left = l1 - l0 >= r1 - r0;
  const float a = left ? l0 : r0, b = left ? l1 : r1;
  std::string shown = text;
  float tw = ImGui::CalcTextSize(shown.c_str()).x, x = 0;
  if (tw > b - a) shown = short_text, tw = ImGui::CalcTextSize(shown.c_str()).x;
  x = tw <= b - a ? a + 0.5f * (b - a - tw) : at.x + 0.5f * (w - tw);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImU32 colour = ImGui::GetColorU32(ImGuiCol_Text);
  const float ty = at.y + st.FramePadding.y;
  dl->PushClipRect({at.x, at.y}, {at.x + w, at.y + fh}, true);
  dl->AddText({x, ty}, colour, shown.c_str());
  dl->PopClipRect();
  const std::string name = visible(label);
  if (!name.empty()) dl->AddText({at.x + w + st.ItemInnerSpacing.x, ty}, colour, name.c_str());
  SliderPlace& place = slider_places()[name.empty() ? std::string(label).substr(2) : name];
  place.frame = {at.x, at.y, w, fh};
  place.grab = {gx, at.y + pad, gw, fh - 2 * pad};
  place.text = {x, ty, tw, ImGui::GetFontSize()};
  place.shown = shown;
  return changed;
}

// The slider's frame: while typed into, ImGui's input box, which parses into
// what the slider holds, so it holds the value; otherwise the track over
// log10(value) (log, with lo > 0) or over the value itself.
bool slider_drawn(const char* label, double* value, double lo, double hi, bool log, const std::string& text,
                  const std::string& short_text) {
  if (ImGui::TempInputIsActive(ImGui::GetID(label)))
    return ImGui::SliderScalar(label, ImGuiDataType_Double, value, &lo, &hi, "%.6g", ImGuiSliderFlags_NoRoundToFormat);
  if (!(log && lo > 0.0 && hi > lo)) return slider_beside(label, value, &lo, &hi, "%.4g", text, short_text);
  const double a = std::log10(lo), b = std::log10(hi);
  double t = *value > 0.0 ? std::clamp(std::log10(*value), a, b) : a;
  if (!slider_beside(label, &t, &a, &b, escaped(text), text, short_text)) return false;
  *value = t <= a ? lo : t >= b ? hi : std::pow(10.0, t);  // the ends exactly, not 10^log10
  return true;
}

// The slider with what is typed into it watched: `refused` gets what was typed
// when the box dropped some of it, and the value is then left as it was.
bool watched_slider(const char* label, double* value, double lo, double hi, bool log, const std::string& text,
                    const std::string& short_text, std::string* refused) {
  const double before = *value;
  watch_typing(label);
  const bool changed = slider_drawn(label, value, lo, hi, log, text, short_text);
  const std::string dropped = typed_refusal(label);
  if (refused) *refused = dropped;
  if (dropped.empty()) return changed;
  *value = before;  // what the box was left holding is not what was typed
  return false;
}

}  // namespace

bool log_slider(const char* label, double* value, double lo, double hi, const std::string& text,
                std::string* refused) {
  return watched_slider(label, value, lo, hi, true, text, text, refused);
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
    const std::string label = labels_above_ ? std::string("##") + p.label : std::string(p.label);
    if (labels_above_) {
      ImGui::TextUnformatted(p.label);
      ImGui::SetNextItemWidth(-FLT_MIN);
    } else {
      ImGui::SetNextItemWidth(-ImGui::CalcTextSize("relaxation threshold").x - ImGui::GetStyle().ItemInnerSpacing.x);
    }
    const ImVec2 at = ImGui::GetCursorScreenPos();
    frames_[p.key] = {at.x, at.y, ImGui::CalcItemWidth(), ImGui::GetFrameHeight()};
    std::string dropped;
    const std::string text = fmt::format("{:.4g} {}", value, p.unit), number = fmt::format("{:.4g}", value);
    watched_slider(label.c_str(), &value, lo, hi, p.kind == LiveKind::Log, text, number, &dropped);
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
