// Warm start of the strong coupling's repeated pressure solves. Within a step the matrix is fixed and
// the right-hand side is affine in the bodies' trial accelerations t, so the solution is too:
// x(t) = x(t_0) + S (t - t_0). With the solutions x_0..x_{k-1} of the trials t_0..t_{k-1} known, the
// part of the next trial's change t_k - t_{k-1} that lies in the span of the earlier changes
// t_{j+1} - t_j has a known solution change: the same combination of x_{j+1} - x_j. The solve then
// starts from x_{k-1} plus that combination instead of from x_{k-1}, and CG has only the rest to do.
#pragma once
#include <Eigen/Dense>
#include <vector>

namespace flotsam {

class LinearWarmStart {
 public:
  // A new step (a new matrix): forget the earlier solutions.
  void start() { count_ = 0; }
  // Before a solve: the trial it solves for; sets x to the extrapolated guess when two or more earlier
  // solutions are known (otherwise x keeps the last solution, the plain warm start).
  void guess(const Eigen::VectorXd& trial, std::vector<double>& x, std::size_t rows);
  // After the solve: its solution, for the trial given to guess().
  void record(const std::vector<double>& x, std::size_t rows);

 private:
  static constexpr int kept = 8;  // the step's last solves that the extrapolation combines
  int count_ = 0;                 // solves recorded this step
  std::vector<Eigen::VectorXd> trial_ = std::vector<Eigen::VectorXd>(kept);
  std::vector<std::vector<double>> solution_ = std::vector<std::vector<double>>(kept);
  Eigen::VectorXd pending_, target_;  // the trial of the solve under way; its change from the newest
  Eigen::MatrixXd dt_;                 // the earlier trial changes, one per column
  // the normal equations of the fit, of at most kept - 1 changes: no allocation in the time step
  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kept - 1, kept - 1>;
  using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kept - 1, 1>;
  Small gram_;
  SmallVector rhs_, gamma_;
};

}  // namespace flotsam
