// Second-order forward-mode automatic differentiation: a Jet2<N> carries a value, its gradient
// and its (symmetric) Hessian with respect to N seeded inputs, so one pass through a function
// built from +, -, *, /, sin and cos gives the value, the exact first and the exact second
// derivatives (no finite differences). Used by the IPOPT peer for the RK4 shooting step.
// Host code; header-only; every operation is O(N^2).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

namespace dp::peer {

template <std::size_t N>
struct Jet2 {
  double v{0.0};
  std::array<double, N> g{};
  std::array<double, N * N> h{};  ///< row-major, symmetric

  Jet2() = default;
  explicit Jet2(double value) : v(value) {}

  /// The i-th independent variable with value `value`.
  static Jet2 variable(double value, std::size_t i) {
    Jet2 j(value);
    j.g[i] = 1.0;
    return j;
  }

  [[nodiscard]] double hess(std::size_t i, std::size_t k) const { return h[i * N + k]; }

  Jet2& operator+=(const Jet2& o) {
    v += o.v;
    for (std::size_t i = 0; i < N; ++i) {
      g[i] += o.g[i];
    }
    for (std::size_t i = 0; i < N * N; ++i) {
      h[i] += o.h[i];
    }
    return *this;
  }
  Jet2& operator-=(const Jet2& o) {
    v -= o.v;
    for (std::size_t i = 0; i < N; ++i) {
      g[i] -= o.g[i];
    }
    for (std::size_t i = 0; i < N * N; ++i) {
      h[i] -= o.h[i];
    }
    return *this;
  }
  Jet2& operator*=(double s) {
    v *= s;
    for (std::size_t i = 0; i < N; ++i) {
      g[i] *= s;
    }
    for (std::size_t i = 0; i < N * N; ++i) {
      h[i] *= s;
    }
    return *this;
  }
  Jet2& operator+=(double s) {
    v += s;
    return *this;
  }
  Jet2& operator-=(double s) {
    v -= s;
    return *this;
  }
};

template <std::size_t N>
Jet2<N> operator+(Jet2<N> a, const Jet2<N>& b) {
  return a += b;
}
template <std::size_t N>
Jet2<N> operator-(Jet2<N> a, const Jet2<N>& b) {
  return a -= b;
}
template <std::size_t N>
Jet2<N> operator-(Jet2<N> a) {
  return a *= -1.0;
}
template <std::size_t N>
Jet2<N> operator+(Jet2<N> a, double s) {
  return a += s;
}
template <std::size_t N>
Jet2<N> operator+(double s, Jet2<N> a) {
  return a += s;
}
template <std::size_t N>
Jet2<N> operator-(Jet2<N> a, double s) {
  return a -= s;
}
template <std::size_t N>
Jet2<N> operator-(double s, Jet2<N> a) {
  a *= -1.0;
  return a += s;
}
template <std::size_t N>
Jet2<N> operator*(Jet2<N> a, double s) {
  return a *= s;
}
template <std::size_t N>
Jet2<N> operator*(double s, Jet2<N> a) {
  return a *= s;
}
template <std::size_t N>
Jet2<N> operator/(Jet2<N> a, double s) {
  return a *= 1.0 / s;
}

/// Product rule: (ab)'' = a'' b + a b'' + a' b'^T + b' a'^T (upper triangle computed, mirrored).
template <std::size_t N>
Jet2<N> operator*(const Jet2<N>& a, const Jet2<N>& b) {
  Jet2<N> r(a.v * b.v);
  for (std::size_t i = 0; i < N; ++i) {
    r.g[i] = a.g[i] * b.v + a.v * b.g[i];
  }
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t k = i; k < N; ++k) {
      const std::size_t ik = i * N + k;
      const double v = a.h[ik] * b.v + a.v * b.h[ik] + a.g[i] * b.g[k] + b.g[i] * a.g[k];
      r.h[ik] = v;
      r.h[k * N + i] = v;
    }
  }
  return r;
}

/// Chain rule for a scalar function f with f(a.v) = f0, f'(a.v) = f1, f''(a.v) = f2.
template <std::size_t N>
Jet2<N> apply_scalar(const Jet2<N>& a, double f0, double f1, double f2) {
  Jet2<N> r(f0);
  for (std::size_t i = 0; i < N; ++i) {
    r.g[i] = f1 * a.g[i];
  }
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t k = i; k < N; ++k) {
      const std::size_t ik = i * N + k;
      const double v = f1 * a.h[ik] + f2 * a.g[i] * a.g[k];
      r.h[ik] = v;
      r.h[k * N + i] = v;
    }
  }
  return r;
}

/// y += s x without temporaries (the linear parts of the model and of RK4).
template <std::size_t N>
void add_scaled(Jet2<N>& y, double s, const Jet2<N>& x) {
  y.v += s * x.v;
  for (std::size_t i = 0; i < N; ++i) {
    y.g[i] += s * x.g[i];
  }
  for (std::size_t i = 0; i < N * N; ++i) {
    y.h[i] += s * x.h[i];
  }
}
inline void add_scaled(double& y, double s, double x) {
  y += s * x;
}

template <std::size_t N>
Jet2<N> sin(const Jet2<N>& a) {
  const double s = std::sin(a.v);
  return apply_scalar(a, s, std::cos(a.v), -s);
}
template <std::size_t N>
Jet2<N> cos(const Jet2<N>& a) {
  const double c = std::cos(a.v);
  return apply_scalar(a, c, -std::sin(a.v), -c);
}

/// Value of a double or a Jet2 (for code templated on the scalar type).
inline double value_of(double x) {
  return x;
}
template <std::size_t N>
double value_of(const Jet2<N>& x) {
  return x.v;
}

}  // namespace dp::peer
