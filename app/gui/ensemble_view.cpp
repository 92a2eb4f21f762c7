#include "gui/ensemble_view.hpp"

#include <imgui.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "granular/error.hpp"
#include "render/ensemble_plots.hpp"
#include "render/png_io.hpp"

namespace granular::gui {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// "0.83050123" -> "0.8305": the table is for reading; summary.csv has every digit.
std::string shorter(const std::string& v) {
  if (v.empty()) return "-";
  if (v.find_first_of(".eE") == std::string::npos) return v;
  try {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", std::stod(v));
    return buf;
  } catch (const std::exception&) {
    return v;
  }
}

}  // namespace

EnsembleView::~EnsembleView() { release(); }

void EnsembleView::release() {
  for (Plot& p : plots_)
    if (p.texture) gl_.DeleteTextures(1, &p.texture);
  plots_.clear();
}

void EnsembleView::close() {
  closing_ = false;
  release();
  rows_.clear();
  header_.clear();
  open_ = false;
  placed_ = false;  // placed afresh when it opens again
}

EnsembleView::Opened EnsembleView::open(const std::string& dir) {
  const fs::path d(dir);
  std::error_code ec;
  if (dir.empty()) return {false, "type an ensemble's folder (the --out of granular ensemble) first"};
  if (!fs::is_directory(d, ec)) return {false, dir + " is not a folder: give the --out folder of a granular ensemble"};
  if (!fs::exists(d / "ensemble.json", ec))
    return {false, dir + " is not an ensemble's folder (no ensemble.json): give the --out folder of a granular ensemble"};
  std::ifstream f(d / "summary.csv");
  if (!f)
    return {false, dir + " holds an ensemble that is not finished (no summary.csv): run the same granular "
                         "ensemble command again to finish it"};
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string line;
  if (std::getline(f, line)) header = split_csv_line(line);
  while (std::getline(f, line))
    if (!line.empty()) rows.push_back(split_csv_line(line));
  if (header.empty() || header.front() != "N" || rows.empty())
    return {false, (d / "summary.csv").string() + " is not an ensemble's summary: run granular ensemble on the folder again"};

  // Every plot there is, as a texture; a PNG that cannot be read is skipped and named.
  std::vector<Plot> plots;
  std::string unreadable;
  for (const std::string& file : render::ensemble_plot_files()) {
    const fs::path p = d / file;
    if (!fs::exists(p, ec)) continue;
    try {
      const render::Image img = render::read_png(p.string());
      Plot plot{file, 0, img.width, img.height};
      gl_.GenTextures(1, &plot.texture);
      gl_.BindTexture(GL_TEXTURE_2D, plot.texture);
      gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
      gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, img.width, img.height, 0, GL_RGB, GL_UNSIGNED_BYTE, img.rgb.data());
      gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      plots.push_back(plot);
    } catch (const Error&) {
      unreadable += (unreadable.empty() ? "" : ", ") + file;
    }
  }
  close();
  open_ = true;
  dir_ = dir;
  header_ = std::move(header);
  rows_ = std::move(rows);
  plots_ = std::move(plots);
  return {true, unreadable.empty() ? "" : "opened " + dir + ", but could not read " + unreadable};
}

std::array<float, 4> EnsembleView::draw(float x, float y, float w, float h) {
  if (closing_) close();  // closed last frame, whose drawing used the textures
  if (!open_) return {0, 0, 0, 0};
  // Over the drawing with a margin as it opens; inside it at every size after
  // (#30 item 2: opened at 1600 x 900 it kept 1015 x 804 at 800 x 600, over the
  // panel, its close button off the screen). It may be moved and resized within;
  // what does not fit scrolls.
  ImGui::SetNextWindowPos({x + 0.03f * w, y + 0.03f * h}, ImGuiCond_Appearing);
  ImGui::SetNextWindowSize({0.94f * w, 0.94f * h}, ImGuiCond_Appearing);
  ImGui::SetNextWindowSizeConstraints({std::min(200.0f, w), std::min(120.0f, h)}, {std::max(w, 1.0f), std::max(h, 1.0f)});
  if (placed_) {
    const float sw = std::min(size_[0], w), sh = std::min(size_[1], h);
    const float px = std::clamp(pos_[0], x, std::max(x, x + w - sw)), py = std::clamp(pos_[1], y, std::max(y, y + h - sh));
    if (px != pos_[0] || py != pos_[1]) ImGui::SetNextWindowPos({px, py}, ImGuiCond_Always);
  }
  bool keep = true;
  ImGui::Begin(("Ensemble: " + dir_ + "###ensemble").c_str(), &keep, ImGuiWindowFlags_NoSavedSettings);
  const ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
  pos_ = {pos.x, pos.y}, size_ = {size.x, size.y}, placed_ = true;
  // The summary, the columns a reader wants first; summary.csv has them all.
  const char* wanted[] = {"N", "seeds", "nu_J_mean", "nu_J_sd", "nu_c_mean", "Z_c_mean", "Z_c_sd",
                          "beta", "beta_err", "psi", "psi_err"};
  std::vector<int> cols;
  for (const char* name : wanted)
    for (std::size_t i = 0; i < header_.size(); ++i)
      if (header_[i] == name) cols.push_back(static_cast<int>(i));
  // Scrolls sideways in a narrow window instead of squeezing the columns to nothing.
  const float table_h = (static_cast<float>(rows_.size()) + 1.6f) * ImGui::GetTextLineHeightWithSpacing();
  if (!cols.empty() && ImGui::BeginTable("ensemble_summary", static_cast<int>(cols.size()),
                                         ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg |
                                             ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_ScrollX,
                                         {0.0f, table_h})) {
    for (int c : cols) ImGui::TableSetupColumn(header_[static_cast<std::size_t>(c)].c_str());
    ImGui::TableHeadersRow();
    for (const auto& row : rows_) {
      ImGui::TableNextRow();
      for (std::size_t k = 0; k < cols.size(); ++k) {
        ImGui::TableSetColumnIndex(static_cast<int>(k));
        const auto c = static_cast<std::size_t>(cols[k]);
        ImGui::TextUnformatted(c < row.size() ? shorter(row[c]).c_str() : "-");
      }
    }
    ImGui::EndTable();
  }
  if (plots_.empty()) ImGui::TextWrapped("No plots in this folder (an ensemble run without OpenGL draws none).");
  // The plots at the window's width, two a row when it is wide.
  const float avail = ImGui::GetContentRegionAvail().x;
  const int per_row = avail > 1100 ? 2 : 1;
  const float spacing = ImGui::GetStyle().ItemSpacing.x;
  const float pw = (avail - spacing * static_cast<float>(per_row - 1)) / static_cast<float>(per_row);
  for (std::size_t i = 0; i < plots_.size(); ++i) {
    const Plot& p = plots_[i];
    if (i % static_cast<std::size_t>(per_row) != 0) ImGui::SameLine();
    ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(p.texture)),
                 {pw, pw * static_cast<float>(p.height) / static_cast<float>(p.width)});
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", (fs::path(dir_) / p.file).string().c_str());
  }
  scroll_max_y_ = ImGui::GetScrollMaxY();
  ImGui::End();
  if (!keep) closing_ = true;
  return {pos.x, pos.y, size.x, size.y};
}

}  // namespace granular::gui
