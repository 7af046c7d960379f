// SPH smoothing kernels W(r, h) = sigma_D / h^D * w(q), q = r/h, with compact support q < q_max.
//
// Each shape is a tiny struct: its dimensionless profile w(q), dw/dq, support q_max and the
// normalisation sigma_D that makes the integral of W over R^D equal to one. Kernel<Shape, D>
// evaluates it for a fixed h inline, so the pair loop pays no virtual call or branch on kind.
#pragma once

#include <cmath>
#include <string>

#include "types.hpp"

namespace edacsph {

constexpr double kPi = 3.14159265358979323846;

// The profiles are written without data-dependent branches: each piece of a spline is clamped at
// zero with max(0, .) (a clamped piece contributes an exact zero, so the sum is rounded exactly as
// the piecewise form) and the support is applied with one final select, so that a pair loop over
// many neighbours vectorises. The values are bitwise those of the piecewise definitions. Every
// function is forced inline: in a long rate function GCC may otherwise call one from the pair
// loop, which then runs scalar.
namespace detail {
EDACSPH_INLINE inline double pos(double x) { return x > 0.0 ? x : 0.0; }
}  // namespace detail

// Cubic B-spline (Monaghan & Lattanzio 1985), support 2h.
struct CubicSpline {
  static constexpr const char* name = "cubic";
  static constexpr double q_max = 2.0;
  static constexpr double sigma(int dim) { return dim == 2 ? 10.0 / (7.0 * kPi) : 1.0 / kPi; }
  EDACSPH_INLINE static double w(double q) {
    const double t = detail::pos(2.0 - q);
    const double outer = 0.25 * t * t * t;                     // 1 <= q < 2 (zero beyond)
    const double inner = 1.0 - 1.5 * q * q * (1.0 - 0.5 * q);  // q < 1
    return q < 1.0 ? inner : outer;
  }
  EDACSPH_INLINE static double dwdq(double q) {
    const double t = detail::pos(2.0 - q);
    const double outer = -0.75 * t * t;
    const double inner = q * (-3.0 + 2.25 * q);
    return q < 1.0 ? inner : (q < 2.0 ? outer : 0.0);
  }
};

// Quintic B-spline (Morris, Fox & Zhu 1997), support 3h.
struct QuinticSpline {
  static constexpr const char* name = "quintic";
  static constexpr double q_max = 3.0;
  static constexpr double sigma(int dim) { return dim == 2 ? 7.0 / (478.0 * kPi) : 1.0 / (120.0 * kPi); }
  EDACSPH_INLINE static double w(double q) {
    const double a = detail::pos(3.0 - q), b = detail::pos(2.0 - q), c = detail::pos(1.0 - q);
    const double a2 = a * a, b2 = b * b, c2 = c * c;
    double s = a2 * a2 * a;
    s -= 6.0 * b2 * b2 * b;
    s += 15.0 * c2 * c2 * c;
    return s;
  }
  EDACSPH_INLINE static double dwdq(double q) {
    const double a = detail::pos(3.0 - q), b = detail::pos(2.0 - q), c = detail::pos(1.0 - q);
    const double a2 = a * a, b2 = b * b, c2 = c * c;
    double s = -5.0 * a2 * a2;
    s += 30.0 * b2 * b2;
    s -= 75.0 * c2 * c2;
    return q < 3.0 ? s : 0.0;
  }
};

// Wendland C2 (Wendland 1995; Dehnen & Aly 2012 normalisation), support 2h.
// PySPH calls this one WendlandQuintic.
struct WendlandC2 {
  static constexpr const char* name = "wendland2";
  static constexpr double q_max = 2.0;
  static constexpr double sigma(int dim) { return dim == 2 ? 7.0 / (4.0 * kPi) : 21.0 / (16.0 * kPi); }
  EDACSPH_INLINE static double w(double q) {
    const double t = detail::pos(1.0 - 0.5 * q), t2 = t * t;
    const double s = t2 * t2 * (2.0 * q + 1.0);
    return q < 2.0 ? s : 0.0;
  }
  EDACSPH_INLINE static double dwdq(double q) {
    const double t = detail::pos(1.0 - 0.5 * q);
    const double s = -5.0 * q * t * t * t;  // d/dq[(1-q/2)^4 (2q+1)]
    return q < 2.0 ? s : 0.0;
  }
};

// Wendland C4 (Dehnen & Aly 2012), support 2h.
struct WendlandC4 {
  static constexpr const char* name = "wendland4";
  static constexpr double q_max = 2.0;
  static constexpr double sigma(int dim) { return dim == 2 ? 9.0 / (4.0 * kPi) : 495.0 / (256.0 * kPi); }
  EDACSPH_INLINE static double w(double q) {
    const double t = detail::pos(1.0 - 0.5 * q), t2 = t * t;
    const double s = t2 * t2 * t2 * (35.0 / 12.0 * q * q + 3.0 * q + 1.0);
    return q < 2.0 ? s : 0.0;
  }
  EDACSPH_INLINE static double dwdq(double q) {
    const double t = detail::pos(1.0 - 0.5 * q), t2 = t * t;
    const double s = -(7.0 / 3.0) * q * (2.0 + 5.0 * q) * t2 * t2 * t;  // d/dq of w, factored
    return q < 2.0 ? s : 0.0;
  }
};

enum class KernelKind { Cubic = 0, Quintic = 1, WendlandC2 = 2, WendlandC4 = 3 };

// A kernel shape bound to a fixed smoothing length h in dimension D.
template <class Shape, int D>
struct Kernel {
  using shape = Shape;
  static constexpr int dim = D;
  double h, inv_h, norm, grad_norm, radius, radius2;

  explicit Kernel(double h_) : h(h_) {
    if (!(h_ > 0.0) || !std::isfinite(h_)) throw InputError("kernel: h must be a positive finite number");
    inv_h = 1.0 / h;
    norm = Shape::sigma(D) * std::pow(inv_h, D);
    grad_norm = norm * inv_h;
    radius = Shape::q_max * h;
    radius2 = radius * radius;
    if (!std::isfinite(grad_norm) || !std::isfinite(radius2))
      throw InputError("kernel: h = " + std::to_string(h_) + " is out of range (the kernel normalisation overflows)");
  }

  EDACSPH_INLINE double W(double r) const { return norm * Shape::w(r * inv_h); }
  // dW/dr; the gradient with respect to x_i is dWdr(r) * x_ij / r.
  EDACSPH_INLINE double dWdr(double r) const { return grad_norm * Shape::dwdq(r * inv_h); }
  // (1/r) dW/dr, finite at r = 0 (every shape has dw/dq = O(q) there), so that
  // grad_i W_ij = F(r) x_ij with no division in the pair loop.
  EDACSPH_INLINE double F(double r) const {
    const double f = dWdr(r) / r;  // 0/0 at r = 0 is discarded by the select
    return r < 1e-12 * h ? 0.0 : f;
  }
  EDACSPH_INLINE Vec<D> gradient(const Vec<D>& xij, double r) const { return F(r) * xij; }
};

// Call f with a value of Kernel<Shape, D> for the run-time kind: the one place a kind is dispatched.
template <int D, class F>
decltype(auto) with_kernel(KernelKind kind, double h, F&& f) {
  switch (kind) {
    case KernelKind::Cubic: return f(Kernel<CubicSpline, D>(h));
    case KernelKind::Quintic: return f(Kernel<QuinticSpline, D>(h));
    case KernelKind::WendlandC2: return f(Kernel<WendlandC2, D>(h));
    case KernelKind::WendlandC4: return f(Kernel<WendlandC4, D>(h));
  }
  throw InputError("unknown kernel kind");
}

inline double kernel_support_factor(KernelKind kind) {
  switch (kind) {
    case KernelKind::Cubic: return CubicSpline::q_max;
    case KernelKind::Quintic: return QuinticSpline::q_max;
    case KernelKind::WendlandC2: return WendlandC2::q_max;
    case KernelKind::WendlandC4: return WendlandC4::q_max;
  }
  throw InputError("unknown kernel kind");
}

}  // namespace edacsph
