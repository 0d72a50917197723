// Time-series and depth-profile analysis; definitions and sources are given
// with each declaration in series_analysis.hpp.
#include "observables/series_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace granseg {

namespace {

constexpr double nan_v = std::numeric_limits<double>::quiet_NaN();

// First index i >= from with direction * (z[i] - level) >= 0, i.e. the first
// sample at or beyond `level` when moving in `direction` (+1 rising, -1 sinking).
std::optional<std::size_t> first_passage(std::span<const double> z, double level, double direction,
                                         std::size_t from = 0) {
  for (std::size_t i = from; i < z.size(); ++i) {
    if (direction * (z[i] - level) >= 0.0) return i;
  }
  return std::nullopt;
}

}  // namespace

double median_of(std::vector<double> v) {
  const std::size_t n = v.size();
  const std::size_t mid = n / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (n % 2 == 1) return upper;
  const double lower = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

// ---------------------------------------------------------------------------

std::size_t mser_truncation(std::span<const double> y, std::size_t batch) {
  if (batch == 0 || y.size() < 2 * batch) return 0;
  const std::size_t m = y.size() / batch;  // complete batches
  std::vector<double> means(m);
  for (std::size_t b = 0; b < m; ++b) {
    double s = 0.0;
    for (std::size_t j = 0; j < batch; ++j) s += y[b * batch + j];
    means[b] = s / static_cast<double>(batch);
  }
  // Backward Welford accumulation: after adding batch k, (mean, m2) describe
  // batches k..m-1, i.e. a truncation of k batches. m2 = sum (Y_i - mean)^2.
  const std::size_t k_max = (m - 1) / 2;  // k < m/2
  double mean = 0.0, m2 = 0.0;
  std::size_t count = 0;
  std::size_t best_k = 0;
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> stat(k_max + 1);
  for (std::size_t idx = m; idx-- > 0;) {
    ++count;
    const double delta = means[idx] - mean;
    mean += delta / static_cast<double>(count);
    m2 += delta * (means[idx] - mean);
    if (idx <= k_max) {
      const double c = static_cast<double>(count);
      stat[idx] = m2 / (c * c);
    }
  }
  for (std::size_t k = 0; k <= k_max; ++k) {
    if (stat[k] < best) {  // strict: ties go to the smallest k
      best = stat[k];
      best_k = k;
    }
  }
  return best_k * batch;
}

// ---------------------------------------------------------------------------

MeanStd mean_std(std::span<const double> y) {
  MeanStd r;
  r.n = y.size();
  if (y.empty()) {
    r.mean = nan_v;
    r.stddev = nan_v;
    return r;
  }
  double s = 0.0;
  for (double v : y) s += v;
  r.mean = s / static_cast<double>(y.size());
  if (y.size() < 2) {
    r.stddev = nan_v;
    return r;
  }
  double ss = 0.0, sc = 0.0;  // sc: compensation term of the corrected two-pass formula
  for (double v : y) {
    const double d = v - r.mean;
    ss += d * d;
    sc += d;
  }
  ss -= sc * sc / static_cast<double>(y.size());
  r.stddev = std::sqrt(std::max(0.0, ss) / static_cast<double>(y.size() - 1));
  return r;
}

LinearFit linear_fit(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size()) throw std::invalid_argument("linear_fit: x and y differ in size");
  LinearFit f;
  f.n = x.size();
  f.slope = f.intercept = f.slope_stderr = nan_v;
  if (f.n < 2) return f;
  const double nd = static_cast<double>(f.n);
  double xbar = 0.0, ybar = 0.0;
  for (std::size_t i = 0; i < f.n; ++i) {
    xbar += x[i];
    ybar += y[i];
  }
  xbar /= nd;
  ybar /= nd;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < f.n; ++i) {
    const double dx = x[i] - xbar;
    sxx += dx * dx;
    sxy += dx * (y[i] - ybar);
  }
  if (!(sxx > 0.0)) return f;
  f.slope = sxy / sxx;
  f.intercept = ybar - f.slope * xbar;
  if (f.n < 3) return f;
  double ssr = 0.0;
  for (std::size_t i = 0; i < f.n; ++i) {
    const double r = (y[i] - ybar) - f.slope * (x[i] - xbar);
    ssr += r * r;
  }
  f.slope_stderr = std::sqrt(ssr / (nd - 2.0) / sxx);
  return f;
}

// ---------------------------------------------------------------------------

TracerMigration analyse_tracer(std::span<const double> t, std::span<const double> x_unwrapped,
                               std::span<const double> z, double bead_diameter, std::size_t batch) {
  if (t.size() != z.size() || x_unwrapped.size() != z.size())
    throw std::invalid_argument("analyse_tracer: t, x and z differ in size");
  if (!(bead_diameter > 0.0)) throw std::invalid_argument("analyse_tracer: bead_diameter must be > 0");
  TracerMigration r;
  if (z.empty()) {
    r.h = r.h_std = r.z_release = r.transient_end_time = nan_v;
    return r;
  }
  r.transient_end_index = mser_truncation(z, batch);
  r.transient_end_time = t[r.transient_end_index];
  const MeanStd ms = mean_std(z.subspan(r.transient_end_index));
  r.h = ms.mean;
  r.h_std = ms.stddev;
  r.h_samples = ms.n;
  if (ms.n >= 3) {
    const auto ts = t.subspan(r.transient_end_index);
    const LinearFit trend = linear_fit(ts, z.subspan(r.transient_end_index));
    r.drift = trend.slope * (ts.back() - ts.front());
    r.converged = std::abs(r.drift) < std::max(r.h_std, 0.5 * bead_diameter);
  }
  r.z_release = z[0];
  const double gap = r.h - r.z_release;
  r.migrated = std::abs(gap) >= 2.0 * bead_diameter;
  if (!r.migrated) return r;

  const double dir = gap > 0.0 ? 1.0 : -1.0;
  const auto i10 = first_passage(z, r.z_release + 0.1 * gap, dir);
  const auto i90 = first_passage(z, r.z_release + 0.9 * gap, dir);
  if (!i90) return r;  // cannot happen (some sample lies at or beyond the mean h), kept for safety
  r.settling_time = t[*i90] - t[0];
  r.settling_distance_d = (x_unwrapped[*i90] - x_unwrapped[0]) / bead_diameter;
  // i10 <= i90 always (the 10 % level is reached no later than the 90 % one).
  const std::size_t n_fit = *i90 - *i10 + 1;
  r.fit_t_begin = t[*i10];
  r.fit_t_end = t[*i90];
  r.fit_samples = n_fit;
  if (n_fit < 5) return r;
  const LinearFit f = linear_fit(t.subspan(*i10, n_fit), z.subspan(*i10, n_fit));
  if (std::isfinite(f.slope)) {
    r.v_sink = f.slope;
    r.v_sink_stderr = f.slope_stderr;
  }
  return r;
}

// ---------------------------------------------------------------------------

double sphere_volume_in_slab(double r, double zc, double z1, double z2) {
  if (!(r > 0.0) || !(z2 > z1)) return 0.0;
  const double a = std::clamp(z1 - zc, -r, r);
  const double b = std::clamp(z2 - zc, -r, r);
  if (!(b > a)) return 0.0;
  // pi * int_a^b (r^2 - u^2) du
  return std::numbers::pi * (r * r * (b - a) - (b * b * b - a * a * a) / 3.0);
}

double disk_area_in_strip(double r, double zc, double z1, double z2) {
  if (!(r > 0.0) || !(z2 > z1)) return 0.0;
  const double a = std::clamp(z1 - zc, -r, r);
  const double b = std::clamp(z2 - zc, -r, r);
  if (!(b > a)) return 0.0;
  // int_a^b 2 sqrt(r^2 - u^2) du
  const auto prim = [r](double u) {
    const double s = std::asin(std::clamp(u / r, -1.0, 1.0));
    return u * std::sqrt(std::max(0.0, r * r - u * u)) + r * r * s;
  };
  return prim(b) - prim(a);
}

FreeSurface free_surface_height(std::span<const double> z_bin_centres,
                                std::span<const double> packing_fraction, double bead_diameter) {
  if (z_bin_centres.size() != packing_fraction.size())
    throw std::invalid_argument("free_surface_height: z and packing fraction differ in size");
  if (!(bead_diameter > 0.0))
    throw std::invalid_argument("free_surface_height: bead_diameter must be > 0");
  for (std::size_t i = 1; i < z_bin_centres.size(); ++i)
    if (!(z_bin_centres[i] > z_bin_centres[i - 1]))
      throw std::invalid_argument("free_surface_height: bin centres must be strictly increasing");

  FreeSurface fs;
  fs.h_max = fs.h_max_d = fs.bulk = nan_v;
  const std::size_t n = z_bin_centres.size();
  std::optional<std::size_t> top;
  for (std::size_t i = n; i-- > 0;) {
    if (packing_fraction[i] > 0.0) {
      top = i;
      break;
    }
  }
  if (!top) return fs;

  const double H = z_bin_centres[*top];
  const double lo_z = 0.25 * H, hi_z = 0.75 * H;
  std::vector<double> window;
  std::optional<std::size_t> start;
  for (std::size_t i = 0; i <= *top; ++i) {
    if (z_bin_centres[i] >= lo_z && z_bin_centres[i] <= hi_z) {
      if (!start) start = i;
      window.push_back(packing_fraction[i]);
    }
  }
  if (window.empty()) {  // coarse profile: fall back on all non-empty bins
    for (std::size_t i = 0; i <= *top; ++i) {
      if (packing_fraction[i] > 0.0) {
        if (!start) start = i;
        window.push_back(packing_fraction[i]);
      }
    }
  }
  fs.bulk = median_of(window);
  fs.bulk_bins = window.size();
  const double half = 0.5 * fs.bulk;
  for (std::size_t j = *start + 1; j < n; ++j) {
    const double p0 = packing_fraction[j - 1], p1 = packing_fraction[j];
    if (p0 >= half && p1 < half) {
      const double z0 = z_bin_centres[j - 1], z1 = z_bin_centres[j];
      fs.h_max = z0 + (half - p0) * (z1 - z0) / (p1 - p0);
      fs.h_max_d = fs.h_max / bead_diameter;
      break;
    }
  }
  return fs;
}

}  // namespace granseg
