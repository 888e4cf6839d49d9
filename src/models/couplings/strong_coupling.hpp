// bullet-shell (and bullet's containers, jointed bodies and bodies with a structure): a shell of
// boundary particles whose acceleration enters the pressure solve through their wall condition, while the
// pressure sets the body's acceleration; the two are iterated to agreement within the step (an explicit
// hand-off is unstable once the added mass exceeds the body's mass). ISPH only: under WCSPH the shell's
// force is handed over once a step.
#pragma once
#include "coupling.hpp"
#include "interface_quasi_newton.hpp"

namespace flotsam {

template <int Dim>
class StrongCoupling final : public Coupling<Dim> {
 public:
  explicit StrongCoupling(const RunContext<Dim>& run) : run_(run) {}
  bool add_pressure_solve(Isph<Dim>& fluid, const std::string& solver) override;
  void save(StateArchive& a) const override;
  void restore(const StateArchive& a) override;

 private:
  void iterate(Isph<Dim>& f);  // one step's sub-iterations
  void solve(Isph<Dim>& f);    // a pressure solve, its CG iterations counted
  // One sub-iteration: the accelerations the last wrench implies against the trial ones; returns the
  // largest residual, m/s^2 (angular accelerations times the body's radius of gyration). The trial is
  // then updated by interface quasi-Newton and given to the bodies and their particles.
  double relax();
  // The trial of the smallest residual of this step's sub-iterations given to the bodies again (a step
  // that reached the limit: its wrench is then solved once more); returns that residual.
  double restore_best();
  void give_trial();
  RunContext<Dim> run_;
  // The trial accelerations and residuals, stacked (a, alpha * gyration) per body, the step's best
  // trial, and the weights (body masses) of the quasi-Newton update's norm; the map's output and the
  // next trial
  Eigen::VectorXd trial_, residual_, best_trial_, weight_, x_tilde_, next_trial_;
  InterfaceQuasiNewton quasi_newton_;
  double best_residual_ = 0;
  int iteration_ = 0;
  std::size_t worst_ = 0;  // the body of the largest residual in the last relax()
};

}  // namespace flotsam
