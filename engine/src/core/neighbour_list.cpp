#include "neighbour_list.hpp"

#include <algorithm>
#include <cmath>

namespace granular {

void NeighbourList::build(const State& s, const Box& box, double skin, ThreadPool* pool) {
  const int n = s.size();
  const int n_free = s.n_free;
  skin_ = skin;
  const double r_max = n > 0 ? s.radius.maxCoeff() : 0.5;
  const double cutoff = 2.0 * r_max + skin;

  // Cell grid. x (and y in a periodic box) spans the period; otherwise y spans the
  // particles. Fewer than 3 cells along a periodic axis would make the +-1 stencil
  // visit a cell twice, so the stencil below is deduplicated instead of assumed.
  const double W = box.width;
  double y_lo = 0.0, span_y = box.height;
  if (!box.periodic_y) {
    y_lo = n > 0 ? s.y.minCoeff() : 0.0;
    span_y = n > 0 ? s.y.maxCoeff() - y_lo : 1.0;
    span_y = std::max(span_y, cutoff);
  }
  // At most about four cells a particle: a nearly empty cell (a frame read from
  // a file) would otherwise ask for more cells than memory holds. Larger cells
  // list the same pairs (partners are sorted), so the list does not change.
  double fx = std::max(1.0, std::floor(W / cutoff)), fy = std::max(1.0, std::floor(span_y / cutoff));
  const double most = 4.0 * n + 64.0;
  if (fx * fy > most) {
    const double shrink = std::sqrt(most / (fx * fy));
    fx = std::clamp(std::floor(fx * shrink), 1.0, most);
    fy = std::clamp(std::floor(fy * shrink), 1.0, std::max(1.0, std::floor(most / fx)));
  }
  const int nx = static_cast<int>(fx), ny = static_cast<int>(fy);
  const double cx = W / nx;
  const double cy = span_y / ny;
  const int n_cells = nx * ny;

  auto cell_x = [&](double x) { return std::clamp(static_cast<int>(x / cx), 0, nx - 1); };
  auto cell_y = [&](double y) { return std::clamp(static_cast<int>((y - y_lo) / cy), 0, ny - 1); };

  // Counting sort of particles into cells.
  cell_of_.resize(static_cast<std::size_t>(n));
  cell_start_.assign(static_cast<std::size_t>(n_cells) + 1, 0);
  for (int i = 0; i < n; ++i) {
    double xi = s.x[i], yi = s.y[i];
    if (box.lees_edwards) {  // grains are not wrapped in y there: file each by its image in the box
      const double k = std::floor(yi / box.height);
      yi -= k * box.height;
      xi -= k * box.shear_x;
      xi -= W * std::floor(xi / W);
    }
    const int c = cell_y(yi) * nx + cell_x(xi);
    cell_of_[i] = c;
    ++cell_start_[c + 1];
  }
  for (int c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  // Each cell's particles in ascending index (the fill goes in index order), with
  // their positions and radii beside them: the search below reads a cell as one
  // contiguous run instead of gathering from three arrays.
  items_.resize(static_cast<std::size_t>(n));
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (int i = 0; i < n; ++i) items_[fill_[cell_of_[i]]++] = {s.x[i], s.y[i], s.radius[i], i};

  // The partners of grains [begin, end) into out, each grain's count into
  // start_[i + 1] (made offsets below). Every grain on its own, so ranges listed
  // apart and put end to end are the serial list, pair for pair.
  // Lees-Edwards: a row of cells across the y seam is seen shifted by shear_x, so
  // there the stencil takes the five columns around the shifted one.
  const int seam_shift = box.lees_edwards ? static_cast<int>(std::floor(box.shear_x / cx)) : 0;
  const bool periodic_y = box.periodic_y, lees_edwards = box.lees_edwards;
  const double H = box.height;
  // Fewer than 3 cells along a periodic axis (the stencil would visit a cell
  // twice) or a sheared seam: the stencil is built with modulos and deduplicated.
  const bool general = lees_edwards || nx < 3 || (periodic_y && ny < 3);
  auto list_range = [&](int begin, int end, std::vector<int>& out) {
    const Item* const items = items_.data();
    const int* const cs = cell_start_.data();
    const int* const cell_of = cell_of_.data();
    const double* const px = s.x.data();
    const double* const py = s.y.data();
    const double* const pr = s.radius.data();
    std::vector<int> found(64);
    // The stencil as runs of cells [from, to): a row's cells are adjacent in
    // items_, so the 3 x 3 cells around are three runs (two more at the seam).
    int run_from[15], run_to[15];
    int n_runs = 0, stencil_of = -1;
    const double half_w = 0.5 * W, half_h = 0.5 * H;
    for (int i = begin; i < end; ++i) {
      const int c = cell_of[i];
      if (c != stencil_of) {  // consecutive grains mostly share a cell (spatial_order.hpp)
        stencil_of = c;
        n_runs = 0;
        const int ix = c % nx, iy = c / nx;
        if (!general) {
          // At least 3 cells along each periodic axis, no shear: the 3 x 3 cells
          // around are distinct, wrapped by a compare (integer division was
          // what this loop cost most on dilute scenes).
          for (int dy = -1; dy <= 1; ++dy) {
            int jy = iy + dy;
            if (jy < 0 || jy >= ny) {
              if (!periodic_y) continue;
              jy = jy < 0 ? ny - 1 : 0;
            }
            const int row = jy * nx;
            if (ix == 0) {
              run_from[n_runs] = row + nx - 1, run_to[n_runs++] = row + nx;
              run_from[n_runs] = row, run_to[n_runs++] = row + 2;
            } else if (ix == nx - 1) {
              run_from[n_runs] = row + nx - 2, run_to[n_runs++] = row + nx;
              run_from[n_runs] = row, run_to[n_runs++] = row + 1;
            } else {
              run_from[n_runs] = row + ix - 1, run_to[n_runs++] = row + ix + 2;
            }
          }
        } else {
          int stencil[15], n_stencil = 0;
          for (int dy = -1; dy <= 1; ++dy) {
            int jy = iy + dy;
            int x_from = ix - 1, x_to = ix + 1;
            if (lees_edwards && (jy < 0 || jy >= ny)) {
              const int shift = jy < 0 ? seam_shift : -seam_shift;  // below the seam: images sit shear_x to the left
              x_from = ix + shift - 2, x_to = ix + shift + 2;
            }
            if (periodic_y) {
              jy = (jy + ny) % ny;
            } else if (jy < 0 || jy >= ny) {
              continue;
            }
            for (int jx0 = x_from; jx0 <= x_to; ++jx0) {
              const int jx = ((jx0 % nx) + nx) % nx;
              const int cc = jy * nx + jx;
              if (std::find(stencil, stencil + n_stencil, cc) == stencil + n_stencil) stencil[n_stencil++] = cc;
            }
          }
          for (int k = 0; k < n_stencil; ++k) run_from[n_runs] = stencil[k], run_to[n_runs++] = stencil[k] + 1;
        }
      }
      // Into found[] (room for every particle of the stencil) through a plain
      // pointer, without a branch on the outcome: which partners are in reach
      // follows no pattern, and push_back's tests and mispredicted branches were
      // most of this loop's time.
      int candidates = 0;
      for (int k = 0; k < n_runs; ++k) candidates += cs[run_to[k]] - cs[run_from[k]];
      if (static_cast<int>(found.size()) < candidates) found.resize(static_cast<std::size_t>(candidates));
      int* const f = found.data();
      int count = 0;
      const double xi = px[i], yi = py[i], ri = pr[i];
      for (int k = 0; k < n_runs; ++k) {
        const int hi = cs[run_to[k]];
        for (int m = cs[run_from[k]]; m < hi; ++m) {
          const Item& it = items[m];
          double ddx = xi - it.x, ddy = yi - it.y;
          if (lees_edwards) {
            sheared_separation(box, ddx, ddy);
          } else {  // minimum_image, as selects
            ddx = ddx > half_w ? ddx - W : (ddx < -half_w ? ddx + W : ddx);
            if (periodic_y) ddy = ddy > half_h ? ddy - H : (ddy < -half_h ? ddy + H : ddy);
          }
          const double reach = ri + it.radius + skin;
          f[count] = it.index;
          count += (it.index > i) & (ddx * ddx + ddy * ddy < reach * reach);
        }
      }
      // Partners by index (a handful: insertion sort).
      for (int a = 1; a < count; ++a) {
        const int v = f[a];
        int b = a;
        for (; b > 0 && f[b - 1] > v; --b) f[b] = f[b - 1];
        f[b] = v;
      }
      out.insert(out.end(), f, f + count);
      start_[i + 1] = count;
    }
  };

  start_.assign(static_cast<std::size_t>(n_free) + 1, 0);
  const int parts = pool && n_free >= kParallelGrains ? pool->size() : 1;
  auto bound = [&](int k) { return static_cast<int>(static_cast<long long>(n_free) * k / parts); };
  if (parts == 1) {
    partner_.clear();
    partner_.reserve(static_cast<std::size_t>(n_free) * 6);
    list_range(0, n_free, partner_);
    for (int i = 0; i < n_free; ++i) start_[i + 1] += start_[i];
  } else {
    // Each thread lists its range of grains into a chunk of its own; the counts
    // become offsets, and each thread copies its chunk into place.
    chunks_.resize(static_cast<std::size_t>(parts));
    pool->run([&](int k) {
      chunks_[k].clear();
      chunks_[k].reserve(static_cast<std::size_t>(bound(k + 1) - bound(k)) * 6);
      list_range(bound(k), bound(k + 1), chunks_[k]);
    });
    for (int i = 0; i < n_free; ++i) start_[i + 1] += start_[i];
    partner_.resize(static_cast<std::size_t>(start_[n_free]));
    pool->run([&](int k) { std::copy(chunks_[k].begin(), chunks_[k].end(), partner_.begin() + start_[bound(k)]); });
  }

  x0_ = s.x.head(n_free);
  y0_ = s.y.head(n_free);
  valid_ = true;
  ++builds_;
}

bool NeighbourList::needs_rebuild(const State& s, const Box& box) const {
  if (!valid_ || x0_.size() != s.n_free) return true;
  const double limit2 = 0.25 * skin_ * skin_;
  for (int i = 0; i < s.n_free; ++i) {
    const double dx = minimum_image(s.x[i] - x0_[i], box.width);
    double dy = s.y[i] - y0_[i];
    if (box.periodic_y) dy = minimum_image(dy, box.height);
    if (dx * dx + dy * dy > limit2) return true;
  }
  return false;
}

}  // namespace granular
