// Analysis of measured time series and depth profiles: pure functions on
// plain numbers (no I/O, no engine types). Used to turn a tracer trajectory
// into the paper's observables (Thomas & D'Ortona, PRE 97, 022903 (2018),
// section "Rough incline"): the equilibrium depth h with its standard
// deviation, the sinking velocity v_sink, the settling distance, and the
// free-surface height h_max of the flow.
//
// Conventions: z is the height above the base (z = 0), as in the paper ("h is
// calculated from the flow bottom to the tracer center"); x is the flow
// direction, unwrapped across the periodic boundary; SI units throughout.
// Inputs are assumed finite (no NaN handling).
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace granseg {

// ---------------------------------------------------------------------------
// Warm-up truncation
// ---------------------------------------------------------------------------

// MSER-m truncation point (m = `batch`, MSER-5 by default).
// Source: K. P. White, "An effective truncation heuristic for bias reduction
// in simulation output", Simulation 69(6), 323-334 (1997); K. P. White,
// M. J. Cobb, S. C. Spratt, "A comparison of five steady-state truncation
// heuristics for simulation", Proc. Winter Simulation Conf. (2000).
// Definition: y is cut into M = floor(n / batch) non-overlapping batches
// (the n mod batch trailing samples are ignored) with means Y_1..Y_M. For a
// truncation of k batches,
//     MSER(k) = sum_{i=k+1..M} (Y_i - Ybar_k)^2 / (M - k)^2,
// Ybar_k the mean of Y_{k+1..M}. The truncation is the k minimising MSER(k),
// searched over the first half of the batches only (0 <= k < M/2: a minimum
// in the second half means the series is too short to show a steady state,
// and the last few batches would otherwise give a spurious minimum); ties go
// to the smallest k. Returns k * batch, a sample index into y (the first
// sample kept). Series shorter than 2 * batch samples (or batch == 0) give 0.
std::size_t mser_truncation(std::span<const double> y, std::size_t batch = 5);

// ---------------------------------------------------------------------------
// Elementary statistics
// ---------------------------------------------------------------------------

struct MeanStd {
  double mean = 0.0;  // arithmetic mean; NaN when n == 0
  double stddev = 0.0;  // SAMPLE standard deviation, sqrt(sum (y-mean)^2 / (n-1)); NaN when n < 2
  std::size_t n = 0;
};
// Mean and sample (n - 1, Bessel-corrected) standard deviation; two-pass.
MeanStd mean_std(std::span<const double> y);

// Median of a non-empty vector (the two middle values averaged for even sizes).
double median_of(std::vector<double> v);

struct LinearFit {
  double slope = 0.0;         // b of y = a + b x; NaN when n < 2 or all x equal
  double intercept = 0.0;     // a; NaN when slope is NaN
  double slope_stderr = 0.0;  // sqrt( [sum r_i^2 / (n-2)] / sum (x_i - xbar)^2 ), r_i the residuals; NaN when n < 3
  std::size_t n = 0;
};
// Ordinary least squares of y on x (centred sums, so large offsets in x,
// e.g. times late in a run, do not lose precision). Throws
// std::invalid_argument when x and y differ in size.
LinearFit linear_fit(std::span<const double> x, std::span<const double> y);

// ---------------------------------------------------------------------------
// Tracer migration
// ---------------------------------------------------------------------------

struct TracerMigration {
  // Transient: MSER-5 truncation of z(t).
  std::size_t transient_end_index = 0;  // first sample of the steady part
  double transient_end_time = 0.0;      // t[transient_end_index]
  // Equilibrium depth: the paper's "h is the mean of z(t), the initial
  // convergence time being removed"; h_std the sample standard deviation of
  // z over the same samples (the paper's error bars).
  double h = 0.0;
  double h_std = 0.0;
  std::size_t h_samples = 0;
  // Is the part after the transient stationary? MSER only searches the first
  // half of the series, so a tracer still migrating at the end of a run also
  // gets an "h". drift = slope of a least-squares line through z over the
  // steady part times its duration; converged = |drift| < max(h_std, d/2).
  // A heuristic, not a test: a run whose tracer is not converged needs to be
  // longer before its h means anything.
  double drift = 0.0;
  bool converged = false;
  // Release and whether the tracer travelled at all: a tracer released at
  // its equilibrium depth has no meaningful sinking velocity or settling
  // distance. migrated = |h - z_release| >= 2 * bead_diameter.
  double z_release = 0.0;  // z[0]
  bool migrated = false;
  // Sinking (or rising) velocity: least-squares slope of z(t) between the
  // first passage at 10 % and the first passage at 90 % of the way from
  // z_release to h (both samples included). "First passage" at a level is
  // the first sample at or beyond the level in the direction of migration,
  // which is well defined on noisy data. Negative when sinking (the paper's
  // v_sink = -0.0105 m/s for d_t/d = 8). nullopt when not migrated or when
  // the window holds fewer than 5 samples.
  std::optional<double> v_sink;         // [m/s]
  std::optional<double> v_sink_stderr;  // standard error of the slope [m/s]
  std::optional<double> fit_t_begin;    // t at the 10 % first passage
  std::optional<double> fit_t_end;      // t at the 90 % first passage
  std::optional<std::size_t> fit_samples;
  // Settling: from release (sample 0) to the first passage at 90 % of the
  // way. settling_distance_d = (x[i90] - x[0]) / bead_diameter, signed
  // (positive downstream for a flow along +x). nullopt when not migrated.
  std::optional<double> settling_time;        // [s]
  std::optional<double> settling_distance_d;  // [bead diameters]
};

// t, x_unwrapped and z are samples of one trajectory (same length, t
// increasing); bead_diameter is the small-bead diameter d (> 0), used for the
// migration criterion and the settling distance. `batch` is the MSER batch
// size. An empty trajectory gives h = h_std = NaN, migrated = false. Throws
// std::invalid_argument on mismatched lengths or bead_diameter <= 0.
TracerMigration analyse_tracer(std::span<const double> t, std::span<const double> x_unwrapped,
                               std::span<const double> z, double bead_diameter,
                               std::size_t batch = 5);

// ---------------------------------------------------------------------------
// Depth profiles
// ---------------------------------------------------------------------------

// Volume of the sphere of radius r centred at height zc lying in the slab
// z1 <= z <= z2 (exact): with a, b the slab edges relative to zc clamped to
// [-r, r], V = pi [ r^2 (b - a) - (b^3 - a^3) / 3 ] (difference of two
// spherical caps). 0 when z2 <= z1 or r <= 0.
double sphere_volume_in_slab(double r, double zc, double z1, double z2);

// Area of the disk of radius r centred at height zc lying in the strip
// z1 <= z <= z2 (exact): with a, b as above,
// A = [ u sqrt(r^2 - u^2) + r^2 asin(u / r) ]_a^b (difference of two circular
// segments). 0 when z2 <= z1 or r <= 0.
double disk_area_in_strip(double r, double zc, double z1, double z2);

// Dimension-generic: the D-dimensional measure (area for D = 2, volume for
// D = 3) of a particle of radius r centred at zc inside z1 <= z <= z2.
template <int D>
double volume_in_slab(double r, double zc, double z1, double z2) {
  static_assert(D == 2 || D == 3, "volume_in_slab: D must be 2 or 3");
  if constexpr (D == 2) {
    return disk_area_in_strip(r, zc, z1, z2);
  } else {
    return sphere_volume_in_slab(r, zc, z1, z2);
  }
}

struct FreeSurface {
  double h_max = 0.0;    // free-surface height [same unit as z]; NaN when not found
  double h_max_d = 0.0;  // h_max / bead_diameter
  double bulk = 0.0;     // bulk packing fraction (median, see below); NaN for an empty profile
  std::size_t bulk_bins = 0;  // bins the median was taken over
};

// Free-surface height h_max from a packing-fraction profile phi(z) given at
// bin centres (strictly increasing, heights measured from the base z = 0).
// Definition (ours; the paper gives h_max without a procedure):
//  - H = centre of the highest non-empty bin (phi > 0);
//  - bulk = median of phi over the bins whose centres lie in [0.25 H, 0.75 H]
//    (this excludes the layered, looser base layer and the surface); when no
//    bin centre falls there (very coarse profile), the median over all
//    non-empty bins;
//  - h_max = the height where phi, scanned upward from the lowest bin of
//    that window, first falls from >= bulk/2 to < bulk/2, linearly
//    interpolated between the two bins. Bins above the top of the flow hold
//    phi = 0, so a profile that reaches its empty bins always crosses;
//    a profile still >= bulk/2 in its last bin gives h_max = NaN.
// An empty (or all-zero) profile gives h_max = bulk = NaN. Throws
// std::invalid_argument on mismatched lengths, non-increasing centres or
// bead_diameter <= 0.
FreeSurface free_surface_height(std::span<const double> z_bin_centres,
                                std::span<const double> packing_fraction, double bead_diameter);

}  // namespace granseg
