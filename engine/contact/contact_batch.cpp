#include "contact/contact_batch.hpp"

#include <cmath>
#include <cstdint>
#include <utility>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace granseg {
namespace {

// f(0), ..., f(D-1), unrolled at compile time: a loop over the components
// inside the loop over contacts would keep the compiler from vectorising it.
template <int D, class F>
[[gnu::always_inline]] inline void each_axis(F&& f) {
  [&]<int... c>(std::integer_sequence<int, c...>) { (f(c), ...); }(std::make_integer_sequence<int, D>{});
}

// a . b over D components, summed in index order (as Eigen's dot).
template <int D>
[[gnu::always_inline]] inline double dot(const double* a, const double* b) {
  double s = a[0] * b[0];
  each_axis<D - 1>([&](int c) { s += a[c + 1] * b[c + 1]; });
  return s;
}

// Every lane is a contact that goes on (contact_law.hpp gives the model):
//   F_n = k_n delta - c v_n, with v_n from the predicted velocity;
//   zeta, the tangential displacement, is first turned into the current
//   tangent plane keeping its length, zeta' = (zeta - zn n) * scale with
//   zn = zeta.n: the normal turns by ~1e-3 rad per step at most, so
//   q = zn^2/|zeta|^2 < 1e-6 and the rescaling sqrt(1/(1-q)) is expanded to
//   second order (error below 1e-18). zeta then integrates the half-step
//   (midpoint) sliding velocity, like a position in Verlet: second order (the
//   predicted velocity would make it backward Euler, first order: 4.5 % error
//   on the tangential restitution at 50 steps a contact).
//   F_t = -k_s zeta, capped at mu |F_n|; while sliding zeta is reset to the
//   cap and the energy the cap takes from the spring is `sliding`.
// The branches (no zeta yet, sliding) are selects, both arms computed, so
// that the loop vectorises; a NaN in an arm not taken is harmless.
template <int D, bool Friction>
[[gnu::always_inline]] inline void evaluate(ContactBatch<D, Friction>& b, const ContactConstants& cc) {
  // Copied out of cc: the stores into b could alias it otherwise.
  const double ratio = cc.stiffness_ratio, mu = cc.friction, dt = cc.dt;
  const double per_mass = cc.normal.per_mass ? 1.0 : 0.0;  // a double: a bool select does not vectorise
  const double k_fixed = cc.normal.k_fixed, k_per_mass = cc.normal.k_per_mass, c_per_mass = cc.normal.c_per_mass;
  const int count = static_cast<int>(b.count);
  for (int k = 0; k < count; ++k) {
    double n[D], vrel[D];
    const double r = std::sqrt(b.r2[k]);
    const double inv_r = 1.0 / r;
    each_axis<D>([&](int c) { n[c] = b.n[c][k] * inv_r, vrel[c] = b.vrel[c][k]; });
    const double m_eff = 1.0 / b.inv_mass_sum[k];
    const double delta = b.rsum[k] - r;
    const double kn = per_mass > 0.0 ? k_per_mass * m_eff : k_fixed;
    const double cn = c_per_mass * m_eff;
    const double ov0 = b.overlap0[k], fn0 = b.fn0[k];  // loaded unconditionally: no branch
    each_axis<D>([&](int c) { b.n[c][k] = n[c]; });
    b.delta[k] = delta, b.k[k] = kn, b.c[k] = cn;
    const double vn = dot<D>(vrel, n);
    const double fn = kn * delta - cn * vn;
    const double fd = fn - kn * delta;  // the dashpot's part, -c vn
    b.vn[k] = vn;
    b.fn[k] = fn;
    b.damping[k] = ov0 <= 0.0 ? fd * delta : 0.5 * (fn0 - kn * ov0 + fd) * (delta - ov0);
    if constexpr (!Friction) {
      each_axis<D>([&](int c) { b.force[c][k] = fn * n[c]; });
      b.sliding[k] = 0.0;
    } else {
      double vh[D], z[D], vt[D], cr[D];
      each_axis<D>([&](int c) { vh[c] = b.vh[c][k], z[c] = b.zeta[c][k]; });
      // w x n, with w = r_i w_i + r_j w_j
      if constexpr (D == 3) {
        const double w0 = b.wsum[0][k], w1 = b.wsum[1][k], w2 = b.wsum[2][k];
        cr[0] = w1 * n[2] - w2 * n[1];
        cr[1] = w2 * n[0] - w0 * n[2];
        cr[2] = w0 * n[1] - w1 * n[0];
      } else {
        const double w = b.wsum[0][k];
        cr[0] = -w * n[1];
        cr[1] = w * n[0];
      }
      const double vhn = dot<D>(vh, n);
      each_axis<D>([&](int c) { vt[c] = vh[c] - vhn * n[c] - cr[c]; });
      // zeta into the current tangent plane
      const double len2 = dot<D>(z, z);
      const bool has_zeta = len2 > 0.0;
      const double zn0 = dot<D>(z, n);
      const double q = zn0 * zn0 / len2;  // NaN without zeta: not selected
      const double zn = has_zeta ? zn0 : 0.0;
      const double scale = has_zeta ? 1.0 + q * (0.5 + 0.375 * q) : 1.0;
      double zold[D], ft[D];
      each_axis<D>([&](int c) {
        zold[c] = (z[c] - zn * n[c]) * scale;
        z[c] = zold[c] + vt[c] * dt;
      });
      const double ks = ratio * kn, limit = mu * std::abs(fn);
      each_axis<D>([&](int c) { ft[c] = -ks * z[c]; });
      const double ft2 = dot<D>(ft, ft);
      const bool slide = ft2 > limit * limit;  // cap the force and the spring
      const double cap = limit / std::sqrt(ft2), inv_ks = -1.0 / ks;
      double zcap[D], sum[D], diff[D];
      each_axis<D>([&](int c) {
        ft[c] = slide ? ft[c] * cap : ft[c];
        zcap[c] = ft[c] * inv_ks;
        sum[c] = zold[c] + zcap[c];
        diff[c] = z[c] - zcap[c];
      });
      const double dissipated = 0.5 * ks * dot<D>(sum, diff);
      b.sliding[k] = slide ? dissipated : 0.0;
      each_axis<D>([&](int c) {
        b.zeta[c][k] = slide ? zcap[c] : z[c];
        b.force[c][k] = fn * n[c] + ft[c];
        b.vt[c][k] = vt[c];
      });
      if constexpr (D == 3) {  // -n x F_t
        b.torque[0][k] = -(n[1] * ft[2] - n[2] * ft[1]);
        b.torque[1][k] = -(n[2] * ft[0] - n[0] * ft[2]);
        b.torque[2][k] = -(n[0] * ft[1] - n[1] * ft[0]);
      } else {
        b.torque[0][k] = -(n[0] * ft[1] - n[1] * ft[0]);
      }
    }
  }
}

}  // namespace

// The AVX2 clone adds no FMA (it is a separate target), and the AVX-512F
// one, whose instruction set has them, is compiled with -ffp-contract=off
// (engine/CMakeLists.txt): every clone rounds alike and a run does not
// depend on the processor it ran on.
#define GRANSEG_CLONES [[gnu::target_clones("avx512f", "avx2", "default")]]
GRANSEG_CLONES void evaluate_contacts(ContactBatch<2, false>& b, const ContactConstants& cc) { evaluate(b, cc); }
GRANSEG_CLONES void evaluate_contacts(ContactBatch<2, true>& b, const ContactConstants& cc) { evaluate(b, cc); }
GRANSEG_CLONES void evaluate_contacts(ContactBatch<3, false>& b, const ContactConstants& cc) { evaluate(b, cc); }
GRANSEG_CLONES void evaluate_contacts(ContactBatch<3, true>& b, const ContactConstants& cc) { evaluate(b, cc); }

#if defined(__x86_64__)
namespace {

// For each 4-bit mask of selected lanes, the vpermd indices that move the
// selected lanes first, in order: of four doubles (two 32-bit words a
// lane) and of four 32-bit words.
struct PackTable {
  alignas(32) std::int32_t doubles[16][8];
  alignas(32) std::int32_t words[16][8];
  int count[16];
  constexpr PackTable() : doubles{}, words{}, count{} {
    for (int m = 0; m < 16; ++m) {
      int n = 0;
      for (int lane = 0; lane < 4; ++lane)
        if (m >> lane & 1) {
          doubles[m][2 * n] = 2 * lane, doubles[m][2 * n + 1] = 2 * lane + 1;
          words[m][n] = lane;
          ++n;
        }
      count[m] = n;
    }
  }
};
constexpr PackTable pack_table;

// The D coordinates at p, in the low lanes of a vector (3D: the fourth lane
// is zero and nothing past the third coordinate is read).
template <int D>
[[gnu::target("avx2"), gnu::always_inline]] inline __m256d load_coordinates(const double* p) {
  if constexpr (D == 3)
    return _mm256_maskload_pd(p, _mm256_setr_epi64x(-1, -1, -1, 0));
  else
    return _mm256_zextpd128_pd256(_mm_loadu_pd(p));
}

// The lanes of v that `pack` selects, first.
[[gnu::target("avx2"), gnu::always_inline]] inline __m256d packed(__m256d v, __m256i pack) {
  return _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(v), pack));
}

// The lines of the beads j of the four pairs at `ahead` (PairGeometry).
template <int D, bool Friction>
[[gnu::always_inline]] inline void prefetch_partners(const PairGeometry<D>& g, const std::uint32_t* ahead) {
  constexpr std::size_t A = D == 3 ? 3 : 1;
  const auto& pt = *g.partners;
#pragma GCC unroll 4
  for (int k = 0; k < 4; ++k) {
    const std::size_t j = ahead[3 * k + 1];
    __builtin_prefetch(g.x + D * j);
    __builtin_prefetch(g.radius + j);
    __builtin_prefetch(pt.vp + D * j);
    __builtin_prefetch(pt.f + D * j);
    __builtin_prefetch(pt.inv_mass + j);
    if constexpr (Friction) {
      __builtin_prefetch(pt.v + D * j);
      __builtin_prefetch(pt.w + A * j);
      __builtin_prefetch(pt.torque + A * j);
    }
  }
}

template <int D, bool Friction>
[[gnu::target("avx2")]] std::size_t select_contacts_avx2(ContactBatch<D, Friction>& b, std::uint32_t* bm,
                                                         const PairGeometry<D>& g, std::size_t& q_io,
                                                         std::size_t to, std::size_t count) {
  constexpr std::size_t capacity = ContactBatch<D, Friction>::capacity;
  const std::size_t stride = g.state_stride;
  const __m256d zero = _mm256_setzero_pd();
  std::size_t q = q_io;
  for (; q + 4 <= to && count + 4 <= capacity; q += 4) {
    const std::uint32_t* w = g.pairs + 3 * q;
    if (g.partners && q + partner_prefetch_ahead + 4 <= to)
      prefetch_partners<D, Friction>(g, w + 3 * partner_prefetch_ahead);
    __m256d dx[4];
    double rsum[4];
    int own = 0;
#pragma GCC unroll 4
    for (int k = 0; k < 4; ++k) {
      const std::uint32_t i = w[3 * k], j = w[3 * k + 1], image = w[3 * k + 2];
      const __m256d xi = load_coordinates<D>(g.x + std::size_t(D) * i);
      const __m256d xj = load_coordinates<D>(g.x + std::size_t(D) * j);
      const __m256d s = load_coordinates<D>(g.shift + std::size_t(D) * image);
      dx[k] = _mm256_sub_pd(xi, _mm256_add_pd(xj, s));
      rsum[k] = g.radius[i] + g.radius[j];
      own |= int(j < g.own_end) << k;
    }
    // Rows (x, y, z) of the four pairs into columns X, Y, Z of four lanes.
    const __m256d t0 = _mm256_unpacklo_pd(dx[0], dx[1]), t1 = _mm256_unpackhi_pd(dx[0], dx[1]);
    const __m256d t2 = _mm256_unpacklo_pd(dx[2], dx[3]), t3 = _mm256_unpackhi_pd(dx[2], dx[3]);
    __m256d col[3];
    col[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
    col[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
    col[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
    __m256d r2 = _mm256_add_pd(_mm256_mul_pd(col[0], col[0]), _mm256_mul_pd(col[1], col[1]));
    if constexpr (D == 3) r2 = _mm256_add_pd(r2, _mm256_mul_pd(col[2], col[2]));
    const __m256d rs = _mm256_setr_pd(rsum[0], rsum[1], rsum[2], rsum[3]);
    const double* ov = g.overlap + q * stride;
    const __m256d overlap = _mm256_setr_pd(ov[0], ov[stride], ov[2 * stride], ov[3 * stride]);
    const __m256d keep = _mm256_or_pd(_mm256_cmp_pd(r2, _mm256_mul_pd(rs, rs), _CMP_LT_OQ),
                                      _mm256_cmp_pd(overlap, zero, _CMP_GT_OQ));
    const int m = _mm256_movemask_pd(keep) & own;
    const __m256i pack = _mm256_load_si256(reinterpret_cast<const __m256i*>(pack_table.doubles[m]));
    for (int c = 0; c < D; ++c) _mm256_storeu_pd(b.n[c] + count, packed(col[c], pack));
    _mm256_storeu_pd(b.r2 + count, packed(r2, pack));
    _mm256_storeu_pd(b.rsum + count, packed(rs, pack));
    const __m256i index = _mm256_add_epi32(_mm256_set1_epi32(int(q)), _mm256_setr_epi32(0, 1, 2, 3, 0, 0, 0, 0));
    const __m256i words = _mm256_load_si256(reinterpret_cast<const __m256i*>(pack_table.words[m]));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(bm + count),
                     _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(index, words)));
    count += std::size_t(pack_table.count[m]);
  }
  q_io = q;
  return count;
}

bool has_avx2() {
  static const bool has = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return has;
}

}  // namespace
#endif

template <int D, bool Friction>
std::size_t select_contacts(ContactBatch<D, Friction>& b, std::uint32_t* bm, const PairGeometry<D>& g,
                            std::size_t& q, std::size_t to, std::size_t count) {
#if defined(__x86_64__)
  if (has_avx2()) return select_contacts_avx2(b, bm, g, q, to, count);
#endif
  return count;
}

template std::size_t select_contacts(ContactBatch<2, false>&, std::uint32_t*, const PairGeometry<2>&, std::size_t&,
                                     std::size_t, std::size_t);
template std::size_t select_contacts(ContactBatch<2, true>&, std::uint32_t*, const PairGeometry<2>&, std::size_t&,
                                     std::size_t, std::size_t);
template std::size_t select_contacts(ContactBatch<3, false>&, std::uint32_t*, const PairGeometry<3>&, std::size_t&,
                                     std::size_t, std::size_t);
template std::size_t select_contacts(ContactBatch<3, true>&, std::uint32_t*, const PairGeometry<3>&, std::size_t&,
                                     std::size_t, std::size_t);

}  // namespace granseg
