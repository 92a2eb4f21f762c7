// The periodic images of what is drawn or picked: one piece of code for the
// renderer's draw list and the GUI's picking. The cell is periodic in x with
// period `width`, and in y too when `periodic_y` (period `height`); positions are
// kept wrapped into [0, period), so one shift each way is enough.
#pragma once

#include <cmath>

namespace granular::render {

struct Periodicity {
  double width = 1.0;
  bool periodic_y = false;
  double height = 0.0;

  // The separation a - b as the nearest image sees it.
  double dx(double a, double b) const { return wrap(a - b, width); }
  double dy(double a, double b) const { return periodic_y ? wrap(a - b, height) : a - b; }
  static double wrap(double d, double period) { return d - period * std::round(d / period); }
};

// Calls emit(sx, sy) for each shift (0 or +-period per periodic axis) that brings
// the box [x0, x1] x [y0, y1] onto the cell: the images to draw, the seam's two
// halves included.
template <class Emit>
void for_each_image(const Periodicity& p, double x0, double y0, double x1, double y1, Emit&& emit) {
  const double sx[3] = {0.0, p.width, -p.width};
  const double sy[3] = {0.0, p.height, -p.height};
  const int ny = p.periodic_y ? 3 : 1;
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < 3; ++ix) {
      if (x1 + sx[ix] < 0.0 || x0 + sx[ix] > p.width) continue;
      if (p.periodic_y && (y1 + sy[iy] < 0.0 || y0 + sy[iy] > p.height)) continue;
      emit(sx[ix], sy[iy]);
    }
}

}  // namespace granular::render
