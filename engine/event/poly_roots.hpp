// Real roots of low-degree polynomials on an interval, by isolation: the roots
// of the derivative (found the same way, recursively down to degree 1) split
// the interval into pieces on which the polynomial is monotone, so each piece
// holds at most one sign change, which bisection then pins to the last
// representable double. No closed form for degree 3 or 4: Cardano/Ferrari lose
// digits to cancellation exactly where a grazing contact needs them.
#pragma once

#include <array>
#include <cstddef>

namespace granseg::poly {

// c[0] + c[1] s + ... + c[N] s^N (Horner).
template <std::size_t N>
double eval(const std::array<double, N + 1>& c, double s) {
  double p = c[N];
  for (std::size_t k = N; k-- > 0;) p = p * s + c[k];
  return p;
}

template <std::size_t N>
std::array<double, N> derivative(const std::array<double, N + 1>& c) {
  std::array<double, N> d{};
  for (std::size_t k = 0; k < N; ++k) d[k] = double(k + 1) * c[k + 1];
  return d;
}

// Bisection of [x0, x1] where p(x0) > 0 != p(x1) > 0, down to adjacent
// doubles; returns the end on x0's side (so a contact time returned as x0
// leaves the pair a hair apart, never overlapping).
template <std::size_t N>
double bisect(const std::array<double, N + 1>& c, double x0, double x1) {
  const bool pos0 = eval<N>(c, x0) > 0;
  for (int it = 0; it < 200; ++it) {
    const double m = 0.5 * (x0 + x1);
    if (m <= x0 || m >= x1) break;
    if ((eval<N>(c, m) > 0) == pos0) x0 = m;
    else x1 = m;
  }
  return x0;
}

template <std::size_t N>
int sign_changes(const std::array<double, N + 1>& c, double a, double b, double* out);

// a, the points in (a, b) where the derivative changes sign, and b, ascending,
// into cuts: p is monotone between neighbours. Returns how many (at most N + 1).
template <std::size_t N>
int monotone_cuts(const std::array<double, N + 1>& c, double a, double b, std::array<double, N + 1>& cuts) {
  int m = 0;
  cuts[m++] = a;
  if constexpr (N >= 2) {
    std::array<double, N - 1> crit{};
    const int k = sign_changes<N - 1>(derivative<N>(c), a, b, crit.data());
    for (int j = 0; j < k; ++j) cuts[m++] = crit[j];
  }
  cuts[m++] = b;
  return m;
}

// Every point in (a, b) where p changes sign (strictly positive on one side,
// not on the other), ascending, into out; returns how many (at most N).
template <std::size_t N>
int sign_changes(const std::array<double, N + 1>& c, double a, double b, double* out) {
  if (!(a < b)) return 0;
  std::array<double, N + 1> cuts{};
  const int m = monotone_cuts<N>(c, a, b, cuts);
  int n = 0;
  bool prev = eval<N>(c, a) > 0;
  for (int j = 1; j < m; ++j) {
    const bool now = eval<N>(c, cuts[j]) > 0;
    if (now != prev) out[n++] = bisect<N>(c, cuts[j - 1], cuts[j]);
    prev = now;
  }
  return n;
}

// The earliest s in [a, b] where p falls from > 0 to <= 0 (the last double
// before it, see bisect); `none` when p does not fall there. p(a) <= 0 does
// not count as a fall at a: a pair touching at a and separating is not
// colliding.
template <std::size_t N>
double first_fall(const std::array<double, N + 1>& c, double a, double b, double none) {
  if (!(a < b)) return none;
  std::array<double, N + 1> cuts{};
  const int m = monotone_cuts<N>(c, a, b, cuts);
  bool prev = eval<N>(c, a) > 0;
  for (int j = 1; j < m; ++j) {
    const bool now = eval<N>(c, cuts[j]) > 0;
    if (prev && !now) return bisect<N>(c, cuts[j - 1], cuts[j]);
    prev = now;
  }
  return none;
}

}  // namespace granseg::poly
