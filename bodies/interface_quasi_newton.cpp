#include "interface_quasi_newton.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace flotsam {

void InterfaceQuasiNewton::start_step() {
  ++step_;
  iteration_ = 0;
  while (!pairs_.empty() && pairs_.back().step < step_ - reuse_) pairs_.pop_back();
}

Eigen::VectorXd InterfaceQuasiNewton::next(const Eigen::VectorXd& x, const Eigen::VectorXd& x_tilde,
                                           const Eigen::VectorXd& weight) {
  const Eigen::VectorXd r = x_tilde - x;
  if (iteration_ > 0) {
    Pair pair{r - last_r_, x_tilde - last_x_tilde_, step_};
    const double d2 = pair.dr.squaredNorm();
    if (d2 > 0) {
      omega_ = std::clamp(-omega_ * last_r_.dot(pair.dr) / d2, -2.0, 2.0);
      pairs_.push_front(std::move(pair));
    }
  }
  last_r_ = r, last_x_tilde_ = x_tilde;
  ++iteration_;
  Eigen::VectorXd out;
  if (update(x, x_tilde, r, weight, out)) return out;
  // the older steps' pairs modelled another regime: this step's own, or relaxation
  while (!pairs_.empty() && pairs_.back().step != step_) pairs_.pop_back();
  if (update(x, x_tilde, r, weight, out)) return out;
  pairs_.clear();
  return x + omega_ * r;
}

bool InterfaceQuasiNewton::update(const Eigen::VectorXd& x, const Eigen::VectorXd& x_tilde, const Eigen::VectorXd& r,
                                  const Eigen::VectorXd& weight, Eigen::VectorXd& out) const {
  if (pairs_.empty()) return false;
  const Eigen::Index n = x.size();
  const Eigen::VectorXd s = weight.cwiseSqrt();
  // Modified Gram-Schmidt over the pairs, newest first; a pair nearly in the span of newer ones is
  // skipped (it would only amplify noise).
  std::vector<Eigen::VectorXd> q;
  std::vector<std::size_t> kept;
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t c = 0; c < pairs_.size() && static_cast<Eigen::Index>(q.size()) < n; ++c) {
    Eigen::VectorXd v = s.cwiseProduct(pairs_[c].dr);
    const double norm0 = v.norm();
    if (norm0 == 0) continue;
    Eigen::VectorXd coef(q.size());
    for (std::size_t k = 0; k < q.size(); ++k) {
      coef[k] = q[k].dot(v);
      v -= coef[k] * q[k];
    }
    const double norm = v.norm();
    if (norm < 1e-2 * norm0) continue;
    const std::size_t j = q.size();
    for (std::size_t k = 0; k < j; ++k) R(k, j) = coef[k];
    R(j, j) = norm;
    q.push_back(v / norm);
    kept.push_back(c);
  }
  const Eigen::Index m = static_cast<Eigen::Index>(q.size());
  if (m == 0) return false;
  // alpha minimises |V alpha + r| (weighted): R alpha = -Q^T r
  Eigen::VectorXd rhs(m);
  const Eigen::VectorXd rw = s.cwiseProduct(r);
  for (Eigen::Index k = 0; k < m; ++k) rhs[k] = -q[k].dot(rw);
  const Eigen::VectorXd alpha = R.topLeftCorner(m, m).triangularView<Eigen::Upper>().solve(rhs);
  out = x_tilde;
  for (Eigen::Index k = 0; k < m; ++k) out += alpha[k] * pairs_[kept[k]].dx_tilde;
  if (!out.allFinite()) return false;
  // the Newton step of an affine map with positive added mass is no longer than the residual
  return s.cwiseProduct(out - x).norm() <= 2.0 * rw.norm();
}

}  // namespace flotsam
