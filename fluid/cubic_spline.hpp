// A natural cubic spline through tabulated samples (t_k, y_k): continuous value, slope and curvature,
// so that a motion read from a table gives its walls a continuous velocity and acceleration (the
// pressure's wall condition needs both; linear interpolation would make the acceleration a train of
// impulses). Natural: zero curvature at both ends. Outside the table the end values are held.
#pragma once
#include <algorithm>
#include <stdexcept>
#include <vector>

namespace flotsam {

class CubicSpline {
 public:
  CubicSpline() = default;
  // t strictly increasing, at least two samples.
  CubicSpline(std::vector<double> t, std::vector<double> y) : t_(std::move(t)), y_(std::move(y)) {
    const std::size_t n = t_.size();
    if (n < 2 || y_.size() != n) throw std::invalid_argument("cubic spline: needs two or more samples");
    // Second derivatives m_k from the tridiagonal system of the natural spline (Thomas algorithm).
    m_.assign(n, 0.0);
    std::vector<double> c(n, 0.0), d(n, 0.0);
    for (std::size_t k = 1; k + 1 < n; ++k) {
      const double h0 = t_[k] - t_[k - 1], h1 = t_[k + 1] - t_[k];
      const double a = h0 / 6, b = (h0 + h1) / 3, cc = h1 / 6;
      const double r = (y_[k + 1] - y_[k]) / h1 - (y_[k] - y_[k - 1]) / h0;
      const double den = b - a * c[k - 1];
      c[k] = cc / den;
      d[k] = (r - a * d[k - 1]) / den;
    }
    for (std::size_t k = n - 2; k >= 1; --k) {
      m_[k] = d[k] - c[k] * m_[k + 1];
      if (k == 1) break;
    }
  }

  double front() const { return t_.front(); }
  double back() const { return t_.back(); }

  // Value, first and second derivative at t.
  void evaluate(double t, double& value, double& slope, double& curvature) const {
    if (t <= t_.front() || t >= t_.back()) {
      value = t <= t_.front() ? y_.front() : y_.back();
      slope = curvature = 0;
      return;
    }
    const std::size_t k = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
    const double h = t_[k + 1] - t_[k], a = (t_[k + 1] - t) / h, b = (t - t_[k]) / h;
    value = a * y_[k] + b * y_[k + 1] + ((a * a * a - a) * m_[k] + (b * b * b - b) * m_[k + 1]) * h * h / 6;
    slope = (y_[k + 1] - y_[k]) / h + ((1 - 3 * a * a) * m_[k] + (3 * b * b - 1) * m_[k + 1]) * h / 6;
    curvature = a * m_[k] + b * m_[k + 1];
  }

 private:
  std::vector<double> t_, y_, m_;
};

}  // namespace flotsam
