#include "fluid_solver.hpp"

#include <array>
#include <stdexcept>
#include <utility>

#include "isph_solver.hpp"
#include "wcsph_solver.hpp"

namespace flotsam {

namespace {
template <class Solver, int Dim>
std::unique_ptr<FluidSolver<Dim>> make(const RunContext<Dim>& run) {
  return std::make_unique<Solver>(run);
}

// The fluid models, by the fluid.model value that selects each.
template <int Dim>
constexpr std::array<std::pair<FluidModel, std::unique_ptr<FluidSolver<Dim>> (*)(const RunContext<Dim>&)>, 2> fluid_models{{
    {FluidModel::isph, make<IsphSolver<Dim>, Dim>},
    {FluidModel::wcsph, make<WcsphSolver<Dim>, Dim>},
}};
}  // namespace

template <int Dim>
std::unique_ptr<FluidSolver<Dim>> make_fluid_solver(const RunContext<Dim>& run) {
  for (const auto& [model, make_solver] : fluid_models<Dim>)
    if (model == run.scene.fluid.model) return make_solver(run);
  throw std::logic_error("fluid.model " + name(run.scene.fluid.model) + " has no solver registered");
}

template std::unique_ptr<FluidSolver<2>> make_fluid_solver(const RunContext<2>&);
template std::unique_ptr<FluidSolver<3>> make_fluid_solver(const RunContext<3>&);

}  // namespace flotsam
