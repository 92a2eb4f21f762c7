// The particle state as a structure of arrays (Eigen arrays, one per quantity).
//
// Free grains come first, [0, n_free); wall particles follow. Wall particles are
// never integrated (docs/physics.md, Boundaries): their velocity stays 0 and their
// force is accumulated only to measure the wall load.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

namespace granular {

enum class GrainKind : std::uint8_t { Free = 0, Bottom = 1, Top = 2 };

struct State {
  Eigen::ArrayXd x, y;    // centre
  Eigen::ArrayXd vx, vy;  // velocity (at t after a full step)
  Eigen::ArrayXd fx, fy;  // total contact force at t
  Eigen::ArrayXd radius, mass, inv_mass;
  std::vector<GrainKind> kind;
  int n_free = 0;

  int size() const { return static_cast<int>(x.size()); }
  void resize(int n);
};

// The simulation cell. With rough walls, x is periodic with period `width` and the
// wall rows sit at y_bottom and y_top (centre lines). A periodic box is periodic in
// both x and y, [0, width) x [0, height).
struct Box {
  bool periodic_y = false;
  double width = 10.0;
  double height = 0.0;    // periodic box only
  double y_bottom = 0.0;  // walls only: centre line of the bottom row
  double y_top = 0.0;     // walls only: centre line of the top row
  double wall_radius = 0.5;
  // Lees-Edwards images (periodic box only): the image one period up sits shear_x
  // to the right, so the simple shear x += gamma y is shear_x += gamma H
  // (World::shear_affine). Once on, grains are no longer wrapped in y, where a
  // wrap would need an x shift; every distance takes sheared_separation().
  bool lees_edwards = false;
  double shear_x = 0.0;

  // The height nu is measured in: between the wall rows' centre lines less one wall
  // diameter (docs/physics.md, What is measured), or the box height when fully periodic.
  double packing_height() const {
    return periodic_y ? height : (y_top - y_bottom) - 2.0 * wall_radius;
  }
  double area() const { return width * packing_height(); }
};

// The minimum-image separation in a Lees-Edwards box, for any dx, dy.
inline void sheared_separation(const Box& b, double& dx, double& dy) {
  const double k = std::nearbyint(dy / b.height);
  dy -= k * b.height;
  dx -= k * b.shear_x;
  dx -= b.width * std::nearbyint(dx / b.width);
}

}  // namespace granular
