// Interface quasi-Newton with least-squares inverse Jacobian (IQN-ILS, Degroote et al. 2009), with the
// secant pairs of the last few steps kept (Degroote & Vierendeels' reuse), for the strong coupling's
// fixed point a = A(a): the bodies' accelerations that the water's wrench implies for trial ones.
//
// A(a) is affine in a where the water's pressure is not clipped and contacts do not switch: a light
// body's residual r = A(a) - a falls with (I + M^-1 M_added) a, one factor per mode, which a single
// relaxation factor fits for one mode only. The secant pairs (differences of residuals and of outputs)
// of this step and the last ones model that map; with them the first update of a step is already a
// Newton step. In the mass-weighted norm that update can be no longer than the residual (the added mass
// is positive semi-definite): an update that is, came from pairs of another regime (clipped pressure,
// a contact that opened) and is dropped with the older pairs, and the step goes on from its own pairs or
// by relaxation.
#pragma once
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "state_archive.hpp"

namespace flotsam {

class InterfaceQuasiNewton {
 public:
  // reuse: how many earlier steps' pairs are kept
  explicit InterfaceQuasiNewton(int reuse = 8) : reuse_(reuse) {}

  void start_step();
  // A checkpoint: the kept pairs (newest first), the relaxation and the counters
  void save(StateArchive& a, const std::string& name) const;
  void restore(const StateArchive& a, const std::string& name);
  // The next trial (into out, not x) from the current trial x and the map's output x_tilde = A(x);
  // weight: per unknown, the weight of the norm in which the update's length is judged (the body's mass).
  void next(const Eigen::VectorXd& x, const Eigen::VectorXd& x_tilde, const Eigen::VectorXd& weight,
            Eigen::VectorXd& out);

 private:
  struct Pair {
    Eigen::VectorXd dr, dx_tilde;  // differences of residuals and of outputs between two iterations
    long step = 0;
  };
  bool update(const Eigen::VectorXd& x, const Eigen::VectorXd& x_tilde, const Eigen::VectorXd& weight,
              Eigen::VectorXd& out);
  void drop_oldest();

  int reuse_;
  long step_ = 0;
  int iteration_ = 0;
  double omega_ = 0.5;  // relaxation when no pair is at hand (Aitken's, carried over the steps)
  // The pairs live in a pool whose slots are reused, so that a step allocates nothing once the pool has
  // grown to the pairs of `reuse` steps; order_ holds their slots, newest first.
  std::vector<Pair> pool_;
  std::vector<std::size_t> order_, free_;
  Eigen::VectorXd r_, last_r_, last_x_tilde_;
  // update()'s scratch: the orthonormalised pairs, R, the kept pairs' slots
  std::vector<Eigen::VectorXd> q_;
  std::vector<std::size_t> kept_;
  Eigen::MatrixXd R_;
  Eigen::VectorXd s_, v_, coef_, rw_, alpha_;
};

}  // namespace flotsam
