// An ensemble's folder (granular ensemble) opened in the window: its summary
// table and its plots, in a window of their own over the drawing.
//
// Design note. The plots are the PNGs the ensemble drew (ensemble_plots.hpp),
// shown as textures: the same pictures report.md embeds, so what the window
// shows is what a paper gets. The summary comes from summary.csv. Opening reads
// everything at once and keeps nothing open; a folder that is not an ensemble's,
// or one not finished yet, is refused with the reason and the fix, and the
// window stays as it was. The engine never sees any of this.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "render/gl_api.hpp"

namespace granular::gui {

class EnsembleView {
 public:
  explicit EnsembleView(const render::GlApi& gl) : gl_(gl) {}
  ~EnsembleView();
  EnsembleView(const EnsembleView&) = delete;
  EnsembleView& operator=(const EnsembleView&) = delete;

  struct Opened {
    bool ok = false;
    std::string message;  // why not (naming the fix), or what could not be read of it
  };
  // Reads DIR; on failure what was open stays.
  Opened open(const std::string& dir);
  void close();
  bool is_open() const { return open_ && !closing_; }
  // The window, kept inside (x, y, w, h) (the drawing); closing it closes the
  // view. Returns where it is (x, y, w, h).
  std::array<float, 4> draw(float x, float y, float w, float h);

  const std::string& dir() const { return dir_; }
  int plots() const { return static_cast<int>(plots_.size()); }
  int rows() const { return static_cast<int>(rows_.size()); }
  float scroll_max_y() const { return scroll_max_y_; }  // how far its content scrolls (0: it all fits)

 private:
  struct Plot {
    std::string file;
    unsigned texture = 0;
    int width = 0, height = 0;
  };
  void release();

  const render::GlApi& gl_;
  bool open_ = false;
  bool closing_ = false;  // the window's own close button: the textures go next frame, after this one drew them
  std::string dir_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<Plot> plots_;
  float scroll_max_y_ = 0;
  bool placed_ = false;  // drawn since it opened: pos_ and size_ are its last
  std::array<float, 2> pos_{}, size_{};
};

}  // namespace granular::gui
