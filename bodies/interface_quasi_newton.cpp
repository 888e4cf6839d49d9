#include "interface_quasi_newton.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flotsam {

void InterfaceQuasiNewton::start_step() {
  ++step_;
  iteration_ = 0;
  while (!order_.empty() && pool_[order_.back()].step < step_ - reuse_) drop_oldest();
}

void InterfaceQuasiNewton::save(StateArchive& a, const std::string& name) const {
  std::vector<double> dr, dx;
  std::vector<long> steps;
  for (std::size_t slot : order_) {
    const Pair& pair = pool_[slot];
    dr.insert(dr.end(), pair.dr.data(), pair.dr.data() + pair.dr.size());
    dx.insert(dx.end(), pair.dx_tilde.data(), pair.dx_tilde.data() + pair.dx_tilde.size());
    steps.push_back(pair.step);
  }
  a.put(name + "/pairs_dr", std::move(dr)), a.put(name + "/pairs_dx_tilde", std::move(dx));
  a.put_integers(name + "/pairs_step", steps);
  a.put_integers(name + "/counters", std::vector<long>{step_, iteration_});
  a.put(name + "/omega", omega_);
  a.put(name + "/r", r_), a.put(name + "/last_r", last_r_), a.put(name + "/last_x_tilde", last_x_tilde_);
}

void InterfaceQuasiNewton::restore(const StateArchive& a, const std::string& name) {
  std::vector<long> steps, counters;
  a.get_integers(name + "/pairs_step", steps);
  a.get_integers(name + "/counters", counters);
  const auto& dr = a.reals(name + "/pairs_dr");
  const auto& dx = a.reals(name + "/pairs_dx_tilde");
  const std::size_t n = steps.empty() ? 0 : dr.size() / steps.size();
  if (dr.size() != n * steps.size() || dx.size() != dr.size())
    throw std::runtime_error("checkpoint: the quasi-Newton pairs '" + name + "' are not of one length");
  pool_.assign(steps.size(), Pair{});
  order_.clear(), free_.clear();
  for (std::size_t k = 0; k < steps.size(); ++k) {
    pool_[k].dr = Eigen::Map<const Eigen::VectorXd>(dr.data() + k * n, static_cast<Eigen::Index>(n));
    pool_[k].dx_tilde = Eigen::Map<const Eigen::VectorXd>(dx.data() + k * n, static_cast<Eigen::Index>(n));
    pool_[k].step = steps[k];
    order_.push_back(k);
  }
  step_ = counters.at(0), iteration_ = static_cast<int>(counters.at(1));
  omega_ = a.real(name + "/omega");
  a.get(name + "/r", r_), a.get(name + "/last_r", last_r_), a.get(name + "/last_x_tilde", last_x_tilde_);
}

void InterfaceQuasiNewton::drop_oldest() {
  free_.push_back(order_.back());
  order_.pop_back();
}

void InterfaceQuasiNewton::next(const Eigen::VectorXd& x, const Eigen::VectorXd& x_tilde, const Eigen::VectorXd& weight,
                                Eigen::VectorXd& out) {
  r_ = x_tilde - x;
  if (iteration_ > 0) {
    if (free_.empty()) {
      free_.push_back(pool_.size());
      pool_.emplace_back();
    }
    Pair& pair = pool_[free_.back()];
    pair.dr = r_ - last_r_;
    pair.dx_tilde = x_tilde - last_x_tilde_;
    pair.step = step_;
    const double d2 = pair.dr.squaredNorm();
    if (d2 > 0) {
      omega_ = std::clamp(-omega_ * last_r_.dot(pair.dr) / d2, -2.0, 2.0);
      order_.insert(order_.begin(), free_.back());
      free_.pop_back();
    }
  }
  last_r_ = r_, last_x_tilde_ = x_tilde;
  ++iteration_;
  if (update(x, x_tilde, weight, out)) return;
  // the older steps' pairs modelled another regime: this step's own, or relaxation
  while (!order_.empty() && pool_[order_.back()].step != step_) drop_oldest();
  if (update(x, x_tilde, weight, out)) return;
  while (!order_.empty()) drop_oldest();
  out = x + omega_ * r_;
}

bool InterfaceQuasiNewton::update(const Eigen::VectorXd& x, const Eigen::VectorXd& x_tilde, const Eigen::VectorXd& weight,
                                  Eigen::VectorXd& out) {
  if (order_.empty()) return false;
  const Eigen::Index n = x.size();
  s_ = weight.cwiseSqrt();
  if (static_cast<Eigen::Index>(q_.size()) != n) q_.assign(n, Eigen::VectorXd(n));
  R_.resize(n, n);
  coef_.resize(n);
  kept_.clear();
  // Modified Gram-Schmidt over the pairs, newest first; a pair nearly in the span of newer ones is
  // skipped (it would only amplify noise).
  Eigen::Index m = 0;
  for (std::size_t c = 0; c < order_.size() && m < n; ++c) {
    v_ = s_.cwiseProduct(pool_[order_[c]].dr);
    const double norm0 = v_.norm();
    if (norm0 == 0) continue;
    for (Eigen::Index k = 0; k < m; ++k) {
      coef_[k] = q_[k].dot(v_);
      v_ -= coef_[k] * q_[k];
    }
    const double norm = v_.norm();
    if (norm < 1e-2 * norm0) continue;
    for (Eigen::Index k = 0; k < m; ++k) R_(k, m) = coef_[k];
    R_(m, m) = norm;
    q_[m] = v_ / norm;
    kept_.push_back(order_[c]);
    ++m;
  }
  if (m == 0) return false;
  // alpha minimises |V alpha + r| (weighted): R alpha = -Q^T r
  rw_ = s_.cwiseProduct(r_);
  alpha_.resize(n);
  for (Eigen::Index k = 0; k < m; ++k) alpha_[k] = -q_[k].dot(rw_);
  R_.topLeftCorner(m, m).triangularView<Eigen::Upper>().solveInPlace(alpha_.head(m));
  out = x_tilde;
  for (Eigen::Index k = 0; k < m; ++k) out += alpha_[k] * pool_[kept_[k]].dx_tilde;
  if (!out.allFinite()) return false;
  // the Newton step of an affine map with positive added mass is no longer than the residual
  return s_.cwiseProduct(out - x).norm() <= 2.0 * rw_.norm();
}

}  // namespace flotsam
