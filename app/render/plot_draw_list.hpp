// The headless painter of plots: a plot's layout (plot_layout.hpp) into a
// DrawList the Renderer submits, as for a snapshot, so a PNG plot has the
// pictures' font, colours and pens.
//
// Design note. The draw list has fixed layers: quads, then strokes (lines,
// dots and rings, which are capsules), then glyphs. Rectangles keep the
// layout's order among themselves; every line and point lies over them and
// every text over all, so a dot at the data's edge covers the frame. The layout
// is in pixels from the top, the draw list's from the bottom: painted flipped.
#pragma once

#include "render/draw_list.hpp"
#include "render/font.hpp"
#include "render/plot_layout.hpp"

namespace granular::render {

// The PNG's font and pens for a width x height picture: the renderer's font at
// font_scale_for(width, height), which `font` must be.
PlotLook png_plot_look(int width, int height, const Style& style, const FontAtlas& font);
PlotLayout png_plot_layout(const PlotSpec& spec, int width, int height, const Style& style, const FontAtlas& font);

// The draw list of a laid-out plot.
DrawList plot_draw_list(const PlotLayout& layout, const FontAtlas& font);
// Both in one: the plot as the PNGs draw it.
DrawList build_plot(const PlotSpec& spec, const Style& style, int width, int height, const FontAtlas& font);

}  // namespace granular::render
