#include "coupling.hpp"

#include "couplings/passive_solid_coupling.hpp"
#include "couplings/projected_coupling.hpp"
#include "couplings/strong_coupling.hpp"

namespace flotsam {

namespace {
template <class C, int Dim>
std::unique_ptr<Coupling<Dim>> make(const RunContext<Dim>& run) {
  return std::make_unique<C>(run);
}

// Each coupling, with the bodies that take it (bodies/coupling_model.hpp). The explicit shell needs no
// stage of its own: Bullet's stages hand its wrench over (Simulation::add_body_stages).
template <int Dim>
struct Registered {
  BodyCoupling taken_by;
  std::unique_ptr<Coupling<Dim>> (*make)(const RunContext<Dim>&);
};
template <int Dim>
const Registered<Dim> couplings[] = {
    {BodyCoupling::passive_solid, make<PassiveSolidCoupling<Dim>, Dim>},  // koshizuka-oka
    {BodyCoupling::projected, make<ProjectedCoupling<Dim>, Dim>},         // bullet, a free body under ISPH
    {BodyCoupling::strong_shell, make<StrongCoupling<Dim>, Dim>},         // bullet-shell, and bullet's other bodies
};
}  // namespace

template <int Dim>
std::vector<std::unique_ptr<Coupling<Dim>>> make_couplings(const RunContext<Dim>& run) {
  std::vector<std::unique_ptr<Coupling<Dim>>> out;
  if (!run.bodies) return out;
  for (const auto& c : couplings<Dim>)
    if (run.bodies->any(c.taken_by)) out.push_back(c.make(run));
  return out;
}

template std::vector<std::unique_ptr<Coupling<2>>> make_couplings(const RunContext<2>&);
template std::vector<std::unique_ptr<Coupling<3>>> make_couplings(const RunContext<3>&);

}  // namespace flotsam
