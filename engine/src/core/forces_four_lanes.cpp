// The force kernel for the AVX2 and AVX-512 vector paths (vector_path.hpp): the
// touching pairs of a block of grains, their forces four at a time.
//
// Design note. In three stages per block of grains (up to 256 touching pairs):
//   1. four partners at a time: each listed pair's distance test, the scalar
//      kernel's, the touching partners packed to the front of the block;
//   2. four touching pairs at a time: their forces, dashpot power and energy,
//      each lane doing the scalar kernel's operations in its order (the build
//      has -ffp-contract=off), so every value is the same double;
//   3. scalar, in list order: the sums onto each grain, its partner and the
//      totals, made in the order the scalar kernel makes them.
// So the forces and totals are the baseline's bits (tests/engine/test_vector_path.cpp).
// What it buys: in the scalar kernel a grain's 0 to 7 partners and the touching
// test are branches taken in no pattern, and every mispredicted one discards the
// square roots and divisions in flight; here a grain with up to four partners is
// one pass of stage 1 without a data-dependent branch, and stage 2 has none.
#include "force_kernels.hpp"

#include <algorithm>
#include <array>
#include <vector>

#if GRANULAR_X86_VECTOR_PATHS
#include <immintrin.h>
#endif

namespace granular::detail {

#if GRANULAR_X86_VECTOR_PATHS
namespace {

#define GRANULAR_AVX2 [[gnu::target("avx2")]]

// minimum_image (neighbour_list.hpp) in four lanes: the same two comparisons and
// the same one addition or subtraction; a NaN passes through as it does there.
GRANULAR_AVX2 inline __m256d minimum_image4(__m256d d, __m256d L, __m256d half, __m256d neg_half) {
  const __m256d above = _mm256_cmp_pd(d, half, _CMP_GT_OQ);
  const __m256d below = _mm256_cmp_pd(d, neg_half, _CMP_LT_OQ);
  d = _mm256_blendv_pd(d, _mm256_sub_pd(d, L), above);
  return _mm256_blendv_pd(d, _mm256_add_pd(d, L), below);
}

// Four partners' values: scalar loads put into one vector, which is faster than
// vgatherdpd on the AMD EPYC (Zen 3) this was measured on.
GRANULAR_AVX2 inline __m256d load4(const double* a, int j0, int j1, int j2, int j3) {
  return _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadh_pd(_mm_load_sd(a + j0), a + j1)),
                              _mm_loadh_pd(_mm_load_sd(a + j2), a + j3), 1);
}

// Four pairs' separations (minimum image) and contact distances, as the scalar
// kernel computes them: stage 1 tests them, stage 2 computes them again for the
// touching pairs (keeping them would mean packing four doubles per pair).
struct Separation4 {
  __m256d dx, dy, reach, r2;
};
struct Box4 {
  __m256d w, half_w, neg_half_w, h, half_h, neg_half_h;
};
template <bool PeriodicY>
GRANULAR_AVX2 inline Separation4 separation4(const KernelArrays& a, const Box4& b, __m256d xi, __m256d yi,
                                             __m256d ri, int j0, int j1, int j2, int j3) {
  const __m256d dx = minimum_image4(_mm256_sub_pd(xi, load4(a.x, j0, j1, j2, j3)), b.w, b.half_w, b.neg_half_w);
  __m256d dy = _mm256_sub_pd(yi, load4(a.y, j0, j1, j2, j3));
  if constexpr (PeriodicY) dy = minimum_image4(dy, b.h, b.half_h, b.neg_half_h);
  const __m256d reach = _mm256_add_pd(ri, load4(a.rad, j0, j1, j2, j3));
  return {dx, dy, reach, _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy))};
}

// The byte shuffle that moves the 32-bit lanes set in a 4-bit mask to the front,
// in order (the left-packing of the touching partners).
GRANULAR_AVX2 inline __m128i pack_lanes(int mask) {
  alignas(16) static constexpr auto table = [] {
    std::array<std::array<unsigned char, 16>, 16> t{};
    for (int m = 0; m < 16; ++m) {
      int out = 0;
      for (int l = 0; l < 4; ++l) {
        if (!(m & (1 << l))) continue;
        for (int b = 0; b < 4; ++b) t[m][4 * out + b] = static_cast<unsigned char>(4 * l + b);
        ++out;
      }
      for (int b = 4 * out; b < 16; ++b) t[m][b] = 0x80;  // zero: past the packed lanes, never read
    }
    return t;
  }();
  return _mm_load_si128(reinterpret_cast<const __m128i*>(table[mask].data()));
}

// The contacts of a block of grains, in list order: owner, partner, and what the
// four-lane stage computes for them.
struct Block {
  static constexpr int kContacts = 256;
  std::vector<int> i, j;
  std::vector<double> fx, fy, pe, de;
  void reserve(int n) {
    const std::size_t size = static_cast<std::size_t>(n) + 8;  // + stage 1's last stores, stage 2's dead lanes
    if (i.size() >= size) return;
    i.resize(size), j.resize(size), fx.resize(size), fy.resize(size), pe.resize(size), de.resize(size);
  }
};

template <bool PeriodicY, bool Damped, bool Clamp, bool Totals>
GRANULAR_AVX2 ForceTotals kernel4(const State& s, const Box& box, const NeighbourList& list, const ContactLaw& law,
                                  const Eigen::ArrayXd& vx_a, const Eigen::ArrayXd& vy_a, int i_begin, int i_end,
                                  double* fx, double* fy) {
  ForceTotals t;
  const KernelArrays arrays(s, list, vx_a, vy_a);
  const auto [start, partner, x, y, rad, mass, vx, vy] = arrays;
  const double W = box.width, H = box.height;
  const Box4 b4{_mm256_set1_pd(W), _mm256_set1_pd(0.5 * W), _mm256_set1_pd(-0.5 * W),
                _mm256_set1_pd(H), _mm256_set1_pd(0.5 * H), _mm256_set1_pd(-0.5 * H)};
  const __m256d k = _mm256_set1_pd(law.k_n), g = _mm256_set1_pd(law.gamma_n);
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0), half = _mm256_set1_pd(0.5);
  const __m128i lane = _mm_setr_epi32(0, 1, 2, 3);

  int capacity = Block::kContacts;
  thread_local Block c;  // each thread of a split force pass has its own
  c.reserve(capacity);

  int owner = -1;  // the grain whose sum fxi, fyi holds: added to it when its contacts end
  double fxi = 0.0, fyi = 0.0;
  int i = i_begin;
  while (i < i_end) {
    // Stage 1, four partners at a time: the scalar kernel's distance test (not
    // r2 >= reach^2, so that a NaN is kept as it is there), the touching
    // partners packed to the front in list order. A grain with up to four
    // partners is one pass without a data-dependent branch.
    int n = 0;
    for (; i < i_end; ++i) {
      const int count = start[i + 1] - start[i];
      if (n + count > capacity) {
        if (n > 0) break;  // the block is full: its forces first
        capacity = count;  // one grain with more partners than a block holds
        c.reserve(capacity);
      }
      const __m256d xi = _mm256_set1_pd(x[i]), yi = _mm256_set1_pd(y[i]), ri = _mm256_set1_pd(rad[i]);
      const __m128i owner4 = _mm_set1_epi32(i);
      const int end = start[i + 1];
      for (int m = start[i]; m < end; m += 4) {
        const __m128i live = _mm_cmplt_epi32(lane, _mm_set1_epi32(end - m));  // past the end: j = 0, not touching
        const __m128i j = _mm_maskload_epi32(partner + m, live);
        const auto [dx, dy, reach, r2] =
            separation4<PeriodicY>(arrays, b4, xi, yi, ri, _mm_cvtsi128_si32(j), _mm_extract_epi32(j, 1),
                                   _mm_extract_epi32(j, 2), _mm_extract_epi32(j, 3));
        const __m256d touching = _mm256_and_pd(_mm256_cmp_pd(r2, _mm256_mul_pd(reach, reach), _CMP_NGE_UQ),
                                               _mm256_castsi256_pd(_mm256_cvtepi32_epi64(live)));
        const int mask = _mm256_movemask_pd(touching);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(c.j.data() + n), _mm_shuffle_epi8(j, pack_lanes(mask)));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(c.i.data() + n), owner4);
        n += __builtin_popcount(static_cast<unsigned>(mask));
      }
    }
    // The last vector's dead lanes: a real pair's indices, results never read.
    for (int l = n; l < n + 4; ++l) c.i[l] = c.j[l] = i_begin;
    // Stage 2, four contacts at a time: the scalar kernel's operations, lane by lane.
    for (int b = 0; b < n; b += 4) {
      const int* ci = c.i.data() + b;
      const int* cj = c.j.data() + b;
      const auto [dx, dy, reach, r2] =
          separation4<PeriodicY>(arrays, b4, load4(x, ci[0], ci[1], ci[2], ci[3]), load4(y, ci[0], ci[1], ci[2], ci[3]),
                                 load4(rad, ci[0], ci[1], ci[2], ci[3]), cj[0], cj[1], cj[2], cj[3]);
      const __m256d r = _mm256_sqrt_pd(r2);
      const __m256d overlap = _mm256_sub_pd(reach, r);
      const __m256d apart = _mm256_cmp_pd(r, zero, _CMP_GT_OQ);  // r > 0: n has a direction
      const __m256d inv_r = _mm256_and_pd(apart, _mm256_div_pd(one, r));
      const __m256d nx = _mm256_and_pd(apart, _mm256_mul_pd(dx, inv_r));
      const __m256d ny = _mm256_blendv_pd(one, _mm256_mul_pd(dy, inv_r), apart);
      __m256d v_n = zero;
      __m256d f = _mm256_mul_pd(k, overlap);
      if constexpr (Damped) {
        const __m256d vxi = load4(vx, ci[0], ci[1], ci[2], ci[3]), vxj = load4(vx, cj[0], cj[1], cj[2], cj[3]);
        const __m256d vyi = load4(vy, ci[0], ci[1], ci[2], ci[3]), vyj = load4(vy, cj[0], cj[1], cj[2], cj[3]);
        const __m256d mi = load4(mass, ci[0], ci[1], ci[2], ci[3]), mj = load4(mass, cj[0], cj[1], cj[2], cj[3]);
        v_n = _mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(vxi, vxj), nx), _mm256_mul_pd(_mm256_sub_pd(vyi, vyj), ny));
        const __m256d m_ij = _mm256_div_pd(_mm256_mul_pd(mi, mj), _mm256_add_pd(mi, mj));  // reduced_mass
        f = _mm256_sub_pd(f, _mm256_mul_pd(_mm256_mul_pd(g, m_ij), v_n));
      }
      if constexpr (Clamp) f = _mm256_blendv_pd(f, zero, _mm256_cmp_pd(f, zero, _CMP_LT_OQ));
      _mm256_storeu_pd(c.fx.data() + b, _mm256_mul_pd(f, nx));
      _mm256_storeu_pd(c.fy.data() + b, _mm256_mul_pd(f, ny));
      if constexpr (Totals) {
        const __m256d spring = _mm256_mul_pd(k, overlap);
        _mm256_storeu_pd(c.pe.data() + b, _mm256_mul_pd(_mm256_mul_pd(half, spring), overlap));
        _mm256_storeu_pd(c.de.data() + b, _mm256_mul_pd(_mm256_sub_pd(f, spring), v_n));
      }
    }
    // Stage 3, scalar, in list order: the sums the scalar kernel makes, in its
    // order (Newton's third law). A grain's own sum is added once
    // its contacts end; a grain with none adds +0.0 there, which changes nothing.
    for (int q = 0; q < n; ++q) {
      if (c.i[q] != owner) {
        if (owner >= 0) fx[owner] += fxi, fy[owner] += fyi;
        owner = c.i[q];
        fxi = fyi = 0.0;
      }
      const double fxp = c.fx[q], fyp = c.fy[q];
      fxi += fxp;
      fyi += fyp;
      fx[c.j[q]] -= fxp;
      fy[c.j[q]] -= fyp;
      if constexpr (Totals) {
        t.potential += c.pe[q];
        t.dissipation -= c.de[q];
      }
    }
    if constexpr (Totals) t.contacts += n;
  }
  if (owner >= 0) fx[owner] += fxi, fy[owner] += fyi;
  return t;
}

#undef GRANULAR_AVX2

template <bool PeriodicY, bool Damped, bool Clamp>
ForceKernel pick(bool totals) {
  return totals ? &kernel4<PeriodicY, Damped, Clamp, true> : &kernel4<PeriodicY, Damped, Clamp, false>;
}

template <bool PeriodicY>
ForceKernel pick(bool damped, bool clamp, bool totals) {
  if (!damped) return pick<PeriodicY, false, false>(totals);
  return clamp ? pick<PeriodicY, true, true>(totals) : pick<PeriodicY, true, false>(totals);
}

}  // namespace

ForceKernel four_lane_kernel(bool periodic_y, bool damped, bool clamp, bool totals) {
  return periodic_y ? pick<true>(damped, clamp, totals) : pick<false>(damped, clamp, totals);
}

#else

ForceKernel four_lane_kernel(bool, bool, bool, bool) { return nullptr; }

#endif

}  // namespace granular::detail
