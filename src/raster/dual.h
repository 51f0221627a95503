// A forward-mode dual number with N partial derivatives, used to differentiate the stroke outline
// (offset points, miter tips, round joins) with respect to the few centreline points it depends on.
// The value part is computed by exactly the same operations as plain double code, so outlines built
// with Dual<N> and with double agree bit for bit.
#pragma once

#include <cmath>

namespace aniclipart::raster {

template <int N>
struct Dual {
  double v = 0;
  double d[N] = {};
  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT: constants convert implicitly
  static Dual variable(double value, int slot) {
    Dual x(value);
    x.d[slot] = 1;
    return x;
  }
};

template <int N> Dual<N> operator+(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r(a.v + b.v);
  for (int i = 0; i < N; ++i) r.d[i] = a.d[i] + b.d[i];
  return r;
}
template <int N> Dual<N> operator-(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r(a.v - b.v);
  for (int i = 0; i < N; ++i) r.d[i] = a.d[i] - b.d[i];
  return r;
}
template <int N> Dual<N> operator-(const Dual<N>& a) {
  Dual<N> r(-a.v);
  for (int i = 0; i < N; ++i) r.d[i] = -a.d[i];
  return r;
}
template <int N> Dual<N> operator*(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r(a.v * b.v);
  for (int i = 0; i < N; ++i) r.d[i] = a.d[i] * b.v + a.v * b.d[i];
  return r;
}
template <int N> Dual<N> operator/(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r(a.v / b.v);
  const double inv = 1.0 / (b.v * b.v);
  for (int i = 0; i < N; ++i) r.d[i] = (a.d[i] * b.v - a.v * b.d[i]) * inv;
  return r;
}
template <int N> Dual<N> sqrt(const Dual<N>& a) {
  Dual<N> r(std::sqrt(a.v));
  const double k = r.v > 0 ? 0.5 / r.v : 0;
  for (int i = 0; i < N; ++i) r.d[i] = a.d[i] * k;
  return r;
}
template <int N> Dual<N> cos(const Dual<N>& a) {
  Dual<N> r(std::cos(a.v));
  const double k = -std::sin(a.v);
  for (int i = 0; i < N; ++i) r.d[i] = a.d[i] * k;
  return r;
}
template <int N> Dual<N> sin(const Dual<N>& a) {
  Dual<N> r(std::sin(a.v));
  const double k = std::cos(a.v);
  for (int i = 0; i < N; ++i) r.d[i] = a.d[i] * k;
  return r;
}
template <int N> Dual<N> atan2(const Dual<N>& y, const Dual<N>& x) {
  Dual<N> r(std::atan2(y.v, x.v));
  const double den = x.v * x.v + y.v * y.v;
  const double kx = den > 0 ? -y.v / den : 0, ky = den > 0 ? x.v / den : 0;
  for (int i = 0; i < N; ++i) r.d[i] = x.d[i] * kx + y.d[i] * ky;
  return r;
}

inline double value_of(double x) { return x; }
template <int N> double value_of(const Dual<N>& x) { return x.v; }

}  // namespace aniclipart::raster
