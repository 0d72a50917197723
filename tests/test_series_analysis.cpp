// Tests of observables/series_analysis: MSER-5 truncation, elementary
// statistics, the tracer migration analysis (h, v_sink, settling distance)
// and the depth-profile helpers (slab volumes, free-surface height).
#define BOOST_TEST_MODULE series_analysis
#include <boost/test/unit_test.hpp>

#include "observables/series_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

using namespace granseg;

namespace {

constexpr double pi = std::numbers::pi;

// Portable standard normal deviates: mt19937_64's output sequence is fixed by
// the standard, the distributions of <random> are not.
class Gauss {
 public:
  explicit Gauss(std::uint64_t seed) : rng_(seed) {}
  double operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = uniform(), u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * pi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * pi * u2);
  }

 private:
  double uniform() { return (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53; }  // (0, 1)
  std::mt19937_64 rng_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

double mean_from(const std::vector<double>& y, std::size_t k) {
  double s = 0.0;
  for (std::size_t i = k; i < y.size(); ++i) s += y[i];
  return s / static_cast<double>(y.size() - k);
}

// Synthetic tracer run: constant velocity v from z0 until z reaches h, then
// h plus Gaussian noise of amplitude sigma_after; optional noise sigma_all on
// every sample. The flow carries the tracer along x at constant speed u.
struct Trajectory {
  std::vector<double> t, x, z;
};
Trajectory make_trajectory(double z0, double h, double v, double u, double dt, double duration,
                           double sigma_after, double sigma_all, std::uint64_t seed) {
  Gauss g(seed);
  Trajectory tr;
  const auto n = static_cast<std::size_t>(std::llround(duration / dt)) + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt;
    double z = z0 + v * t;
    const bool arrived = (v < 0.0) ? z <= h : z >= h;
    if (arrived) z = h + sigma_after * g();
    if (i > 0) z += sigma_all * g();
    tr.t.push_back(t);
    tr.x.push_back(u * t);
    tr.z.push_back(z);
  }
  return tr;
}

}  // namespace

// ---------------------------------------------------------------------------
// MSER
// ---------------------------------------------------------------------------

BOOST_AUTO_TEST_CASE(mser_hand_computed_example) {
  // batch = 1, y = {10, 0, 0, 1, 0, 1, 0, 1}: MSER(k) = SS_k / (8-k)^2 is
  // 1.279, 0.0350, 0.0417, 0.0480 for k = 0..3, so k = 1. Dividing by (n-k)
  // instead of (n-k)^2 would give k = 3.
  const std::vector<double> y{10, 0, 0, 1, 0, 1, 0, 1};
  BOOST_TEST(mser_truncation(y, 1) == 1u);
}

BOOST_AUTO_TEST_CASE(mser_searches_first_half_only) {
  // Global minimum (zero spread) at k = 5, in the second half; restricted to
  // k < 4 the minimum is k = 3 (0.128 against 0.222 for k = 2).
  const std::vector<double> y{5, 4, 3, 2, 1, 0, 0, 0};
  BOOST_TEST(mser_truncation(y, 1) == 3u);
}

BOOST_AUTO_TEST_CASE(mser_short_series_and_degenerate_batch) {
  const std::vector<double> y{9, 1, 1, 1, 1, 1, 1, 1, 1};  // 9 < 2 * 5
  BOOST_TEST(mser_truncation(y) == 0u);
  BOOST_TEST(mser_truncation(std::vector<double>{}) == 0u);
  BOOST_TEST(mser_truncation(y, 0) == 0u);
  // A constant series: MSER(k) = 0 for every k, ties go to k = 0.
  BOOST_TEST(mser_truncation(std::vector<double>(100, 0.05)) == 0u);
}

BOOST_AUTO_TEST_CASE(mser_step_offset_truncates_at_the_step) {
  // 100 samples offset by 10 sigma, then stationary noise: the truncation is
  // at the step (a batch boundary) or a few batches after it, never before.
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Gauss g(seed);
    std::vector<double> y(2000);
    for (std::size_t i = 0; i < y.size(); ++i) y[i] = (i < 100 ? 1.0 : 0.0) + 0.1 * g();
    const std::size_t k = mser_truncation(y);
    BOOST_TEST(k % 5 == 0u);
    BOOST_TEST(k >= 100u);
    BOOST_TEST(k <= 250u);
  }
}

BOOST_AUTO_TEST_CASE(mser_exponential_transient) {
  // y = h + A exp(-i/tau) + sigma N(0,1), A = 25 sigma, tau = 200 samples:
  // the transient has decayed to the noise level at i = tau ln 25 = 644.
  const double h = 0.05, A = 0.05, sigma = 0.002, tau = 200.0;
  const std::size_t n = 5000;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Gauss g(seed);
    std::vector<double> y(n);
    for (std::size_t i = 0; i < n; ++i) y[i] = h + A * std::exp(-static_cast<double>(i) / tau) + sigma * g();
    const std::size_t k = mser_truncation(y);
    BOOST_TEST_MESSAGE("seed " << seed << ": truncation " << k);
    BOOST_TEST(k >= 500u);   // 2.5 tau: not before the end of the transient
    BOOST_TEST(k <= 1300u);  // 6.5 tau: not much later either
    const double h_est = mean_from(y, k);
    // Untruncated bias is A tau / n = 2e-3 = sigma; truncated, within 0.1 sigma.
    BOOST_TEST(std::abs(h_est - h) < 0.1 * sigma);
    BOOST_TEST(std::abs(mean_from(y, 0) - h) > 0.5 * sigma);
  }
}

BOOST_AUTO_TEST_CASE(mser_stationary_series_truncates_near_zero) {
  std::vector<std::size_t> ks;
  const std::size_t n = 5000;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    Gauss g(seed);
    std::vector<double> y(n);
    for (auto& v : y) v = 0.05 + 0.002 * g();
    ks.push_back(mser_truncation(y));
  }
  std::sort(ks.begin(), ks.end());
  BOOST_TEST_MESSAGE("stationary: median " << ks[ks.size() / 2] << ", max " << ks.back());
  BOOST_TEST(ks[ks.size() / 2] <= 25u);  // median within the first 0.5 %
  BOOST_TEST(ks.back() <= n / 20);       // never more than 5 %
}

// ---------------------------------------------------------------------------
// Statistics
// ---------------------------------------------------------------------------

BOOST_AUTO_TEST_CASE(mean_std_is_sample_std) {
  const std::vector<double> y{2, 4, 4, 4, 5, 5, 7, 9};  // population std 2
  const MeanStd ms = mean_std(y);
  BOOST_TEST(ms.n == 8u);
  BOOST_TEST(ms.mean == 5.0, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(ms.stddev == std::sqrt(32.0 / 7.0), boost::test_tools::tolerance(1e-14));
  BOOST_TEST(std::isnan(mean_std(std::vector<double>{}).mean));
  BOOST_TEST(std::isnan(mean_std(std::vector<double>{1.0}).stddev));
  BOOST_TEST(mean_std(std::vector<double>{1.0}).mean == 1.0);
}

BOOST_AUTO_TEST_CASE(mean_std_large_offset) {
  // Offset 1e9, spread 1: a one-pass sum-of-squares formula loses all digits.
  std::vector<double> y;
  for (int i = 0; i < 1000; ++i) y.push_back(1e9 + (i % 2 == 0 ? 1.0 : -1.0));
  const MeanStd ms = mean_std(y);
  BOOST_TEST(ms.stddev == std::sqrt(1000.0 / 999.0), boost::test_tools::tolerance(1e-9));
}

BOOST_AUTO_TEST_CASE(linear_fit_exact_line) {
  std::vector<double> x, y;
  for (int i = 0; i < 50; ++i) {
    x.push_back(1000.0 + 0.1 * i);  // offset in x, as for late times in a run
    y.push_back(-0.0105 * x.back() + 12.5);
  }
  const LinearFit f = linear_fit(x, y);
  BOOST_TEST(f.n == 50u);
  BOOST_TEST(f.slope == -0.0105, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(f.intercept == 12.5, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(f.slope_stderr < 1e-9);
}

BOOST_AUTO_TEST_CASE(linear_fit_standard_error_by_hand) {
  // x = 0..3, y = {0, 1, 1, 3}: Sxx = 5, Sxy = 4.5 -> b = 0.9, a = -0.1;
  // residuals {0.1, 0.2, -0.7, 0.4}, SSR = 0.7 -> se = sqrt(0.35 / 5).
  const std::vector<double> x{0, 1, 2, 3}, y{0, 1, 1, 3};
  const LinearFit f = linear_fit(x, y);
  BOOST_TEST(f.slope == 0.9, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(f.intercept == -0.1, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(f.slope_stderr == std::sqrt(0.07), boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(linear_fit_degenerate) {
  BOOST_TEST(std::isnan(linear_fit(std::vector<double>{1.0}, std::vector<double>{2.0}).slope));
  BOOST_TEST(std::isnan(linear_fit(std::vector<double>{1, 1, 1}, std::vector<double>{1, 2, 3}).slope));
  const LinearFit two = linear_fit(std::vector<double>{0, 1}, std::vector<double>{1, 3});
  BOOST_TEST(two.slope == 2.0, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(std::isnan(two.slope_stderr));
  BOOST_CHECK_THROW(linear_fit(std::vector<double>{1, 2}, std::vector<double>{1}), std::invalid_argument);
}

// ---------------------------------------------------------------------------
// Tracer migration
// ---------------------------------------------------------------------------

BOOST_AUTO_TEST_CASE(tracer_sinking_constant_velocity) {
  const double d = 0.006, z0 = 0.09, h = 0.03, v = -0.0105, u = 0.5, dt = 0.01;
  const Trajectory tr = make_trajectory(z0, h, v, u, dt, 40.0, 5e-4, 0.0, 7);
  const TracerMigration m = analyse_tracer(tr.t, tr.x, tr.z, d);

  const double t_arrive = (h - z0) / v;  // 5.714 s
  BOOST_TEST_MESSAGE("transient end " << m.transient_end_time << " s, h = " << m.h << " +- " << m.h_std);
  BOOST_TEST(m.transient_end_time >= t_arrive - 0.2);
  BOOST_TEST(m.transient_end_time <= t_arrive + 5.0);
  BOOST_TEST(m.h == h, boost::test_tools::tolerance(1e-3));
  BOOST_TEST(m.h_std == 5e-4, boost::test_tools::tolerance(0.1));
  BOOST_TEST(m.z_release == z0);
  BOOST_TEST(m.migrated);
  BOOST_TEST(m.converged);

  BOOST_TEST_REQUIRE(m.v_sink.has_value());
  BOOST_TEST(*m.v_sink == v, boost::test_tools::tolerance(0.02));
  BOOST_TEST(*m.v_sink < 0.0);
  BOOST_TEST_REQUIRE(m.fit_t_begin.has_value());
  BOOST_TEST_REQUIRE(m.fit_t_end.has_value());
  // Window: 10 % and 90 % of the way, at t = 0.1 and 0.9 of t_arrive.
  BOOST_TEST(std::abs(*m.fit_t_begin - 0.1 * t_arrive) <= dt + 1e-9);
  BOOST_TEST(std::abs(*m.fit_t_end - 0.9 * t_arrive) <= dt + 1e-9);
  BOOST_TEST(*m.fit_samples >= 400u);

  BOOST_TEST_REQUIRE(m.settling_time.has_value());
  BOOST_TEST_REQUIRE(m.settling_distance_d.has_value());
  const double x90_d = u * 0.9 * t_arrive / d;  // 428.6 d
  BOOST_TEST(std::abs(*m.settling_time - 0.9 * t_arrive) <= dt + 1e-9);
  BOOST_TEST(std::abs(*m.settling_distance_d - x90_d) <= u * dt / d + 1e-6);
}

BOOST_AUTO_TEST_CASE(tracer_still_migrating_is_not_converged) {
  // A run that ends while the tracer still sinks: MSER still returns a
  // truncation, and the drift over the "steady" part flags it.
  const double d = 0.006;
  const Trajectory tr = make_trajectory(0.09, 0.01, -0.0105, 0.5, 0.01, 8.0, 5e-4, 0.0, 3);
  const TracerMigration m = analyse_tracer(tr.t, tr.x, tr.z, d);
  BOOST_TEST_MESSAGE("drift " << m.drift << " h_std " << m.h_std);
  BOOST_TEST(!m.converged);
  BOOST_TEST(m.drift < -0.5 * d);
}

BOOST_AUTO_TEST_CASE(tracer_sinking_noisy_throughout) {
  // Noise of 1 mm on every sample: first passages come early by a few sigma,
  // the slope must still be recovered within 2 %.
  const double d = 0.006, z0 = 0.09, h = 0.03, v = -0.0105, u = 0.5, dt = 0.01;
  for (std::uint64_t seed = 11; seed <= 15; ++seed) {
    const Trajectory tr = make_trajectory(z0, h, v, u, dt, 40.0, 5e-4, 1e-3, seed);
    const TracerMigration m = analyse_tracer(tr.t, tr.x, tr.z, d);
    BOOST_TEST_REQUIRE(m.v_sink.has_value());
    BOOST_TEST(*m.v_sink == v, boost::test_tools::tolerance(0.02));
    BOOST_TEST(*m.v_sink_stderr < 0.01 * std::abs(v));
    BOOST_TEST(m.h == h, boost::test_tools::tolerance(0.01));
    const double x90_d = u * 0.9 * (h - z0) / v / d;
    BOOST_TEST(*m.settling_distance_d == x90_d, boost::test_tools::tolerance(0.1));
  }
}

BOOST_AUTO_TEST_CASE(tracer_rising_has_positive_velocity) {
  const double d = 0.006, z0 = 0.01, h = 0.08, v = 0.02, u = 0.3, dt = 0.01;
  const Trajectory tr = make_trajectory(z0, h, v, u, dt, 30.0, 5e-4, 0.0, 3);
  const TracerMigration m = analyse_tracer(tr.t, tr.x, tr.z, d);
  BOOST_TEST(m.migrated);
  BOOST_TEST_REQUIRE(m.v_sink.has_value());
  BOOST_TEST(*m.v_sink == v, boost::test_tools::tolerance(0.02));
  BOOST_TEST(*m.settling_distance_d == u * 0.9 * (h - z0) / v / d, boost::test_tools::tolerance(0.01));
}

BOOST_AUTO_TEST_CASE(tracer_released_at_equilibrium_has_no_velocity) {
  const double d = 0.006;
  Gauss g(5);
  std::vector<double> t, x, z;
  for (int i = 0; i < 3000; ++i) {
    t.push_back(0.01 * i);
    x.push_back(0.5 * t.back());
    z.push_back(0.05 + 1e-3 * g());
  }
  const TracerMigration m = analyse_tracer(t, x, z, d);
  BOOST_TEST(!m.migrated);
  BOOST_TEST(!m.v_sink.has_value());
  BOOST_TEST(!m.v_sink_stderr.has_value());
  BOOST_TEST(!m.settling_time.has_value());
  BOOST_TEST(!m.settling_distance_d.has_value());
  BOOST_TEST(m.h == 0.05, boost::test_tools::tolerance(2e-3));
  BOOST_TEST(m.h_std == 1e-3, boost::test_tools::tolerance(0.1));
}

BOOST_AUTO_TEST_CASE(tracer_migration_threshold_is_two_diameters) {
  // Noise-free: released 1.5 d or 2.5 d above its final depth.
  const double d = 0.006;
  for (const double gap_d : {1.5, 2.5}) {
    std::vector<double> t, x, z;
    for (int i = 0; i < 500; ++i) {
      t.push_back(0.01 * i);
      x.push_back(0.5 * t.back());
      z.push_back(0.05 + std::max(0.0, gap_d * d - 0.001 * i));  // sinks at 0.1 m/s
    }
    const TracerMigration m = analyse_tracer(t, x, z, d);
    BOOST_TEST(m.h == 0.05, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(m.migrated == (gap_d > 2.0));
    BOOST_TEST(m.v_sink.has_value() == (gap_d > 2.0));
    BOOST_TEST(m.settling_distance_d.has_value() == (gap_d > 2.0));
    if (m.v_sink) BOOST_TEST(*m.v_sink == -0.1, boost::test_tools::tolerance(1e-9));
  }
}

BOOST_AUTO_TEST_CASE(tracer_short_window_gives_no_velocity) {
  // Sinks in four steps: the 10 %-90 % window holds samples 1..4, fewer than 5.
  const double d = 0.006;
  std::vector<double> t, x, z;
  for (int i = 0; i < 200; ++i) {
    t.push_back(0.01 * i);
    x.push_back(0.5 * t.back());
    z.push_back(std::max(0.03, 0.09 - 0.015 * i));
  }
  const TracerMigration m = analyse_tracer(t, x, z, d);
  BOOST_TEST(m.migrated);
  BOOST_TEST(m.h == 0.03, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(*m.fit_samples == 4u);
  BOOST_TEST(!m.v_sink.has_value());
  BOOST_TEST(*m.settling_time == 0.04, boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(tracer_jump_gives_no_velocity_but_settling) {
  // The tracer jumps to h at the second sample: the 10 %-90 % window holds one
  // sample, too few for a fit, but the settling time is defined.
  const double d = 0.006;
  std::vector<double> t, x, z;
  for (int i = 0; i < 200; ++i) {
    t.push_back(0.01 * i);
    x.push_back(0.5 * t.back());
    z.push_back(i == 0 ? 0.09 : 0.03);
  }
  const TracerMigration m = analyse_tracer(t, x, z, d);
  BOOST_TEST(m.migrated);
  BOOST_TEST(!m.v_sink.has_value());
  BOOST_TEST_REQUIRE(m.settling_time.has_value());
  BOOST_TEST(*m.settling_time == 0.01, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(*m.settling_distance_d == 0.005 / d, boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(tracer_input_checks) {
  const std::vector<double> a{0, 1, 2}, b{0, 1};
  BOOST_CHECK_THROW(analyse_tracer(a, a, b, 0.006), std::invalid_argument);
  BOOST_CHECK_THROW(analyse_tracer(a, a, a, 0.0), std::invalid_argument);
  const std::vector<double> empty;
  const TracerMigration m = analyse_tracer(empty, empty, empty, 0.006);
  BOOST_TEST(std::isnan(m.h));
  BOOST_TEST(!m.migrated);
}

// ---------------------------------------------------------------------------
// Slab volumes
// ---------------------------------------------------------------------------

BOOST_AUTO_TEST_CASE(sphere_slab_volumes) {
  const double r = 0.003, zc = 0.05;
  const double whole = 4.0 / 3.0 * pi * r * r * r;
  BOOST_TEST(sphere_volume_in_slab(r, zc, 0.0, 1.0) == whole, boost::test_tools::tolerance(1e-13));
  BOOST_TEST(sphere_volume_in_slab(r, zc, zc, 1.0) == 0.5 * whole, boost::test_tools::tolerance(1e-13));
  BOOST_TEST(sphere_volume_in_slab(r, zc, -1.0, zc) == 0.5 * whole, boost::test_tools::tolerance(1e-13));
  BOOST_TEST(sphere_volume_in_slab(r, zc, zc + r, 1.0) == 0.0);
  BOOST_TEST(sphere_volume_in_slab(r, zc, 0.06, 0.04) == 0.0);  // z2 < z1
  // Cap of height hc: pi hc^2 (3r - hc) / 3.
  const double hc = 0.0012;
  BOOST_TEST(sphere_volume_in_slab(r, zc, zc + r - hc, 1.0) == pi * hc * hc * (3 * r - hc) / 3.0,
             boost::test_tools::tolerance(1e-12));
  BOOST_TEST(sphere_volume_in_slab(r, zc, -1.0, zc - r + hc) == pi * hc * hc * (3 * r - hc) / 3.0,
             boost::test_tools::tolerance(1e-12));
  // Adjacent slabs of width 0.7 mm, offset from the centre, sum to the whole.
  double sum = 0.0;
  for (int i = 0; i < 20; ++i) {
    const double z1 = 0.0443 + 0.0007 * i;
    sum += sphere_volume_in_slab(r, zc, z1, z1 + 0.0007);
  }
  BOOST_TEST(sum == whole, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(volume_in_slab<3>(r, zc, 0.0, 1.0) == whole, boost::test_tools::tolerance(1e-13));
}

BOOST_AUTO_TEST_CASE(disk_strip_areas) {
  const double r = 0.003, zc = 0.05;
  const double whole = pi * r * r;
  BOOST_TEST(disk_area_in_strip(r, zc, 0.0, 1.0) == whole, boost::test_tools::tolerance(1e-13));
  BOOST_TEST(disk_area_in_strip(r, zc, zc, 1.0) == 0.5 * whole, boost::test_tools::tolerance(1e-13));
  BOOST_TEST(disk_area_in_strip(r, zc, -1.0, zc) == 0.5 * whole, boost::test_tools::tolerance(1e-13));
  BOOST_TEST(disk_area_in_strip(r, zc, -1.0, zc - r) == 0.0);
  // Circular segment of height hc: r^2 acos((r - hc)/r) - (r - hc) sqrt(2 r hc - hc^2).
  const double hc = 0.0012;
  const double seg = r * r * std::acos((r - hc) / r) - (r - hc) * std::sqrt(2 * r * hc - hc * hc);
  BOOST_TEST(disk_area_in_strip(r, zc, zc + r - hc, 1.0) == seg, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(disk_area_in_strip(r, zc, -1.0, zc - r + hc) == seg, boost::test_tools::tolerance(1e-12));
  double sum = 0.0;
  for (int i = 0; i < 20; ++i) {
    const double z1 = 0.0443 + 0.0007 * i;
    sum += disk_area_in_strip(r, zc, z1, z1 + 0.0007);
  }
  BOOST_TEST(sum == whole, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(volume_in_slab<2>(r, zc, 0.0, 1.0) == whole, boost::test_tools::tolerance(1e-13));
}

// ---------------------------------------------------------------------------
// Free surface
// ---------------------------------------------------------------------------

BOOST_AUTO_TEST_CASE(free_surface_tanh_profile) {
  // phi = phi0 (1 - tanh((z - H)/w)) / 2, half of phi0 at z = H; a dense
  // base bin (the frozen base layer, 0.65) followed by a loose one (0.2) that
  // a scan from the bottom would take for the surface; bins with
  // phi < 1e-3 phi0 empty, as for a binned particle count.
  const double d = 0.006, phi0 = 0.6, H = 18.7 * d, w = 2.0 * d, dz = 0.5 * d;
  std::vector<double> zc, phi;
  for (int i = 0; i < 60; ++i) {
    const double z = (i + 0.5) * dz;
    double p = 0.5 * phi0 * (1.0 - std::tanh((z - H) / w));
    if (p < 1e-3 * phi0) p = 0.0;
    if (i == 0) p = 0.65;
    if (i == 1) p = 0.2;
    zc.push_back(z);
    phi.push_back(p);
  }
  const FreeSurface fs = free_surface_height(zc, phi, d);
  BOOST_TEST_MESSAGE("h_max = " << fs.h_max_d << " d, bulk = " << fs.bulk);
  // The top non-empty bin is at H + 3.8 w, so the window [0.25, 0.75] of it
  // reaches z = H - 2.9 w where phi = 0.997 phi0: the median sits 0.3 % low,
  // which moves h_max by 0.003 w only.
  BOOST_TEST(fs.bulk == phi0, boost::test_tools::tolerance(5e-3));
  BOOST_TEST(std::abs(fs.h_max - H) < 0.02 * d);
  BOOST_TEST(fs.h_max_d == fs.h_max / d, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(fs.bulk_bins > 10u);
}

BOOST_AUTO_TEST_CASE(free_surface_linear_ramp_is_interpolated_exactly) {
  // phi = 0.6 up to z = 10, linear to 0 at z = 12: phi = 0.3 at z = 11.
  std::vector<double> zc, phi;
  for (int i = 0; i < 56; ++i) {
    const double z = 0.125 + 0.25 * i;
    zc.push_back(z);
    phi.push_back(z <= 10.0 ? 0.6 : std::max(0.0, 0.6 * (12.0 - z) / 2.0));
  }
  const FreeSurface fs = free_surface_height(zc, phi, 1.0);
  BOOST_TEST(fs.bulk == 0.6, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(fs.h_max == 11.0, boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(free_surface_bulk_window_excludes_base_and_surface) {
  // Loose base (0.3) below z = 7, bulk 0.6, linear decay from z = 22 to 0 at
  // z = 30. Over all non-empty bins the median is below 0.6; over the window
  // [0.25, 0.75] x 29.5 it is 0.6, and phi = 0.3 at z = 26 exactly.
  std::vector<double> zc, phi;
  for (int i = 0; i < 40; ++i) {
    const double z = 0.5 + i;
    zc.push_back(z);
    phi.push_back(z < 7.0 ? 0.3 : z < 22.0 ? 0.6 : std::max(0.0, 0.6 * (30.0 - z) / 8.0));
  }
  const FreeSurface fs = free_surface_height(zc, phi, 1.0);
  BOOST_TEST(fs.bulk == 0.6, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(fs.bulk_bins == 15u);  // centres 7.5 .. 21.5
  BOOST_TEST(fs.h_max == 26.0, boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(free_surface_median_ignores_outliers) {
  // A few dense layering bins inside the bulk window do not move the bulk
  // value (a mean would).
  std::vector<double> zc, phi;
  for (int i = 0; i < 40; ++i) {
    const double z = 0.5 + i;
    zc.push_back(z);
    phi.push_back(z < 30.0 ? 0.58 : 0.0);
  }
  phi[10] = phi[11] = 0.9;
  const FreeSurface fs = free_surface_height(zc, phi, 1.0);
  BOOST_TEST(fs.bulk == 0.58, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(fs.h_max == 29.5 + 0.5, boost::test_tools::tolerance(1e-12));  // half-way between 29.5 and 30.5
}

BOOST_AUTO_TEST_CASE(free_surface_empty_and_invalid) {
  const std::vector<double> none;
  const FreeSurface e = free_surface_height(none, none, 0.006);
  BOOST_TEST(std::isnan(e.h_max));
  BOOST_TEST(std::isnan(e.bulk));
  const std::vector<double> z{1, 2, 3}, zeros{0, 0, 0};
  BOOST_TEST(std::isnan(free_surface_height(z, zeros, 0.006).h_max));
  // Still dense in the last bin: no surface in the profile.
  const std::vector<double> dense{0.6, 0.6, 0.6};
  const FreeSurface d = free_surface_height(z, dense, 0.006);
  BOOST_TEST(std::isnan(d.h_max));
  BOOST_TEST(d.bulk == 0.6);
  const std::vector<double> unsorted{1, 3, 2};
  BOOST_CHECK_THROW(free_surface_height(unsorted, dense, 0.006), std::invalid_argument);
  BOOST_CHECK_THROW(free_surface_height(z, std::vector<double>{0.6}, 0.006), std::invalid_argument);
}
