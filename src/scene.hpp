// A scene as an engineer wrote it, validated and with every default filled in. Dimension-agnostic:
// vectors hold `dimension` components. SI units throughout.
#pragma once
#include <algorithm>
#include <array>
#include <limits>
#include <map>
#include <stdexcept>
#include <memory>
#include <string>
#include <vector>

#include "coupling_model.hpp"
#include "named.hpp"
#include "output_field.hpp"
#include "scene_error.hpp"
#include "shape_spec.hpp"

namespace flotsam {

enum class FluidModel { isph, wcsph };
enum class KernelFunction { cubic_spline, wendland_c2 };
enum class Turbulence { none, smagorinsky };  // smagorinsky: Smagorinsky's eddy viscosity (isph)
enum class PoissonSolver { cg, cholmod };
enum class Preconditioner { two_level, two_level_additive, jacobi };  // cg's
enum class DensityDiffusionTerm { none, molteni_colagrossi, antuono };  // wcsph's

inline constexpr std::array<Named<FluidModel>, 2> names(FluidModel) { return {{{FluidModel::isph, "isph"}, {FluidModel::wcsph, "wcsph"}}}; }
inline constexpr std::array<Named<KernelFunction>, 2> names(KernelFunction) {
  return {{{KernelFunction::cubic_spline, "cubic_spline"}, {KernelFunction::wendland_c2, "wendland_c2"}}};
}
inline constexpr std::array<Named<Turbulence>, 2> names(Turbulence) {
  return {{{Turbulence::none, "none"}, {Turbulence::smagorinsky, "smagorinsky"}}};
}
inline constexpr std::array<Named<PoissonSolver>, 2> names(PoissonSolver) {
  return {{{PoissonSolver::cg, "cg"}, {PoissonSolver::cholmod, "cholmod"}}};
}
inline constexpr std::array<Named<Preconditioner>, 3> names(Preconditioner) {
  return {{{Preconditioner::two_level, "two_level"}, {Preconditioner::two_level_additive, "two_level_additive"},
           {Preconditioner::jacobi, "jacobi"}}};
}
inline constexpr std::array<Named<DensityDiffusionTerm>, 3> names(DensityDiffusionTerm) {
  return {{{DensityDiffusionTerm::none, "none"}, {DensityDiffusionTerm::molteni_colagrossi, "molteni_colagrossi"},
           {DensityDiffusionTerm::antuono, "antuono"}}};
}

enum class ProbeKind { pressure, water_level, force, contact };
enum class JointKind { none, hinge, fixed };  // fixed: welded to the world where it starts
enum class TankMotionKind { none, harmonic_translation, harmonic_rotation, table };
enum class TableQuantity { translation, rotation };  // what a tank motion's table gives
enum class BodyValue { position, velocity, speed, angle };  // what a validation entry reads of a body
enum class ErrorMeasure { rms, max };
enum class ValidationQuantity { front, probe, body, draft };  // what a validation entry compares
enum class ForceComponent { none, x, y, z, magnitude };         // what a validation entry reads of a force probe

inline constexpr std::array<Named<ProbeKind>, 4> names(ProbeKind) {
  return {{{ProbeKind::pressure, "pressure"}, {ProbeKind::water_level, "water_level"}, {ProbeKind::force, "force"},
           {ProbeKind::contact, "contact"}}};
}
inline constexpr std::array<Named<JointKind>, 3> names(JointKind) {
  return {{{JointKind::none, "none"}, {JointKind::hinge, "hinge"}, {JointKind::fixed, "fixed"}}};
}
inline constexpr std::array<Named<TankMotionKind>, 4> names(TankMotionKind) {
  return {{{TankMotionKind::none, "none"}, {TankMotionKind::harmonic_translation, "harmonic_translation"},
           {TankMotionKind::harmonic_rotation, "harmonic_rotation"}, {TankMotionKind::table, "table"}}};
}
inline constexpr std::array<Named<TableQuantity>, 2> names(TableQuantity) {
  return {{{TableQuantity::translation, "translation"}, {TableQuantity::rotation, "rotation"}}};
}
inline constexpr std::array<Named<BodyValue>, 4> names(BodyValue) {
  return {{{BodyValue::position, "position"}, {BodyValue::velocity, "velocity"}, {BodyValue::speed, "speed"},
           {BodyValue::angle, "angle"}}};
}
inline constexpr std::array<Named<ForceComponent>, 4> names(ForceComponent) {
  return {{{ForceComponent::x, "x"}, {ForceComponent::y, "y"}, {ForceComponent::z, "z"}, {ForceComponent::magnitude, "magnitude"}}};
}
inline constexpr std::array<Named<ValidationQuantity>, 4> names(ValidationQuantity) {
  return {{{ValidationQuantity::front, "front"}, {ValidationQuantity::probe, "probe"}, {ValidationQuantity::body, "body"},
           {ValidationQuantity::draft, "draft"}}};
}
inline constexpr std::array<Named<ErrorMeasure>, 2> names(ErrorMeasure) {
  return {{{ErrorMeasure::rms, "rms"}, {ErrorMeasure::max, "max"}}};
}

inline constexpr std::array<Named<CouplingModel>, 5> names(CouplingModel) {
  return {{{CouplingModel::bullet, "bullet"}, {CouplingModel::bullet_explicit, "bullet-explicit"},
           {CouplingModel::bullet_shell, "bullet-shell"}, {CouplingModel::koshizuka_oka, "koshizuka-oka"},
           {CouplingModel::obstacle, "obstacle"}}};
}

// Water at the start: a box (world frame), or the water standing in a container body, `depth` deep were
// the container upright (in a tilted one, the same amount below a level surface).
struct WaterBox {
  std::vector<double> min, max;
  std::string container;  // the body's name; empty: a box
  double depth = 0;       // m
};

// A sensor sampled every step: `pressure` at a point (a kernel-weighted mean of the water's pressure,
// as a sensor on a wall reads) or `water_level` over a point of the floor (height along -g).
// A pressure probe with `to` reads the mean over the segment from `position` to `to` (a sensor's face).
// `force` reads the water's force on an obstacle (N), `contact` the force the bodies' contacts put on it
// (all bodies, or the one named in `body`); both three components per sample.
struct Probe {
  std::string name;
  ProbeKind kind = ProbeKind::pressure;
  std::vector<double> position;  // pressure, water_level
  std::vector<double> to;        // empty: a point
  std::string obstacle, body;    // force, contact
  bool reads_force() const { return kind == ProbeKind::force || kind == ProbeKind::contact; }  // on an obstacle, 3 components
};

// A wave-absorbing zone (fluid/damping_zone.hpp): damping starts at the plane through `start` normal to
// end - start and reaches `rate` (1/s) at `end`.
struct DampingZoneSpec {
  std::vector<double> start, end;
  double rate = 0;
};

// A rigid body (or an obstacle, which uses the same fields less its mass and motion).
struct BodySpec {
  std::string name;
  ShapeSpec shape;  // bodies/shapes/shape_spec.hpp; a mesh's file read and checked by the loader
  CouplingModel coupling = CouplingModel::bullet;
  double density = 0, mass = 0;  // one of them is given; the other is derived from the shape's volume
  // position: of the centre of mass, or of the shape's centre when a structure moves that (a container's:
  // the middle of its inner floor), or of a mesh file's origin
  std::vector<double> position, velocity, angular_velocity;  // angular velocity: 3 components (2D: {0, 0, w})
  std::vector<double> orientation;                           // quaternion w, x, y, z (2D: about z)
  double friction = 0.5, restitution = 0;
  // What the body carries that the water does not touch (the pendulum under a sloshing absorber's
  // container): its mass, its centre of mass in the shape's frame (its centre; a container's: the middle of
  // its inner floor) and its inertia about that centre, 2D: about z, 3D: along the shape's axes.
  struct Structure {
    double mass = 0;                  // kg; 0: none
    std::vector<double> centre;       // m, dim components
    std::vector<double> inertia;      // kg m^2: 2D one, 3D three
  } structure;
  double held_until = 0;  // s: a stop holds the body where it starts until then (its water settles)
  // the bodies, obstacles and walls (by name) this one is meant to start overlapping (src/body_inputs.hpp)
  std::vector<std::string> overlaps;
  // A hinge to the world (Bullet bodies): the body turns about `axis` through `pivot` only, held by a
  // torsional spring and a viscous damper, torque -stiffness angle - damping angular velocity, the angle
  // about the axis measured from the body at orientation 0.
  struct Joint {
    JointKind kind = JointKind::none;
    std::vector<double> pivot;          // m, dim components
    std::vector<double> axis{0, 0, 1};  // 3D: the hinge's axis (made unit); 2D: z
    double stiffness = 0;               // N m / rad
    double damping = 0;                 // N m s / rad
  } joint;
};

// A validation entry: a quantity the run extracts every step, compared over a time window with a
// reference, a table or a formula of t; `flotsam run` reports the error and writes /validation/<name>
// (src/validation.hpp, docs/scene-files.md).
struct ValidationSpec {
  std::string name;
  ValidationQuantity quantity = ValidationQuantity::front;
  int axis = 0;          // front: the coordinate it reads; body: the component of `value` (x, y, z)
  std::string probe;     // probe: its name
  ForceComponent component = ForceComponent::none;  // probe: of a force (none for a scalar probe)
  std::string body;      // body, draft: its name
  BodyValue value = BodyValue::position;  // body: what it reads
  std::vector<double> angle_axis{0, 0, 1};  // body angle, 3D: about this axis (made unit)
  std::vector<std::string> levels;          // draft: the water_level probes whose mean is the waterline
  // the reference: a CSV table's two named columns, scaled to seconds and the quantity's unit, or a formula
  std::string file, file_path, time_column, value_column;
  double time_scale = 1, value_scale = 1;
  std::vector<std::array<double, 2>> table;  // (t, value), scaled
  std::string formula;                       // of t (s) and g (|gravity|, m/s^2)
  double from = 0, to = 0;                   // the window (s)
  ErrorMeasure measure = ErrorMeasure::rms;  // the error the tolerance bounds
  bool relative = true;  // errors over the reference's largest magnitude in the window
  double tolerance = 0;
};

struct Scene {
  std::string file;  // where it was read from
  // "file:line:column" (or "--set key") of the keys that checks after loading point at: fluid.spacing,
  // gravity, water, bodies[i], obstacles[i] (their position)
  std::map<std::string, std::string> where;
  std::vector<std::string> warnings;  // what the loader found odd but ran (file:line: key: why), printed by check and run
  std::string at(const std::string& key) const {
    const auto it = where.find(key);
    return it == where.end() ? file : it->second;
  }
  std::string name;
  int dimension = 2;

  struct PressurePoisson {
    PoissonSolver solver = PoissonSolver::cg;
    Preconditioner preconditioner = Preconditioner::two_level_additive;
    // s: the density term of seed 000 eq. (1) takes out a density error over this time, alpha = dt /
    // relaxation_time a step, so that the correction's rate does not depend on the step (docs/methods.md)
    double relaxation_time = 0.01;
    double tolerance = 1e-6;
    int max_iterations = 2000;
  };
  struct Fluid {
    FluidModel model = FluidModel::isph;
    double density = 1000;    // kg/m^3
    double viscosity = 1e-6;  // kinematic, m^2/s
    double spacing = 0;       // m
    double smoothing_ratio = 1.3;  // h / spacing
    KernelFunction kernel = KernelFunction::cubic_spline;
    double free_surface_threshold = 0.95;  // beta
    double neighbour_skin = 0.1;           // Verlet skin, in units of h (docs/performance.md)
    bool shifting = true;                  // Fickian particle shifting
    Turbulence turbulence = Turbulence::none;
    double smagorinsky_constant = 0.12;    // C_s
    PressurePoisson pressure_poisson;
    struct Wcsph {
      double sound_speed = 0;           // c0, m/s; 0: the run derives it (reference_sound_speed)
      double artificial_viscosity = 0;  // Monaghan's alpha; 0: off
      // without any, a dam break gained energy (docs/stability.md)
      DensityDiffusionTerm density_diffusion = DensityDiffusionTerm::antuono;
      double diffusion_coefficient = 0.1;      // delta
      double cfl = 0.4;                        // factor on seed 001 eq. (16), the acoustic limit
    } wcsph;
  } fluid;

  std::vector<double> gravity;

  struct Time {
    double end = 0;
    double cfl = 0.2;  // advective limit of isph, dt <= cfl h / |u|
    double max_dt = 1e-3;  // s; infinity: none, the physics' limits alone (docs/accuracy.md: why not the default)
  } time;

  // Prescribed motion of the tank's walls (fluid/tank_motion.hpp); the scene's geometry is the tank at
  // rest, where the motion starts from at t = 0.
  struct TankMotion {
    TankMotionKind kind = TankMotionKind::none;
    std::vector<double> direction;           // harmonic_translation: dim components, made unit
    double amplitude = 0;                    // m (translation) or rad (rotation)
    double angular_frequency = 0;            // rad/s
    std::vector<double> pivot;               // rotation: the point the tank turns about (m), dim components
    std::vector<double> axis{0, 0, 1};       // rotation: the axis (3D; 2D: z), made unit
    TableQuantity quantity = TableQuantity::translation;  // table
    std::string file, file_path;             // table: as the scene gave it, and where it was read
    std::vector<std::vector<double>> rows;   // table: time (s), then dim displacements (m) or the angle (rad)
    bool starts_off_rest = false;            // table: its motion at t = 0 is not zero (the tank starts turned)
  };
  struct Tank {
    std::vector<double> origin, size;
    std::vector<std::string> walls;
    bool walled(const std::string& wall) const { return std::find(walls.begin(), walls.end(), wall) != walls.end(); }
    int wall_layers = 0;  // 0: enough to fill the kernel support
    TankMotion motion;
  } tank;

  std::vector<WaterBox> water;
  std::vector<Probe> probes;
  std::vector<DampingZoneSpec> damping_zones;
  CouplingModel coupling = CouplingModel::bullet;  // what bodies use unless they say otherwise
  double coupling_tolerance = 1e-3;  // strong coupling: acceleration residual, in units of |g|
  int coupling_iterations = 30;      // strong coupling: sub-iteration limit per step
  double depth = 1;                 // 2D: the depth (m) that gives bodies their mass and Bullet its shapes
  std::vector<BodySpec> bodies;
  // Fixed obstacles (piers, walls, buildings): a name, a shape, position, orientation, friction and
  // restitution; no mass, no motion (coupling "obstacle").
  std::vector<BodySpec> obstacles;

  std::vector<ValidationSpec> validation;

  // What a run's health checks allow (docs/stability.md).
  struct Health {
    double energy_gain = 0.25;  // the largest rise of a fixed tank's energy, of what it held above the floor
    double through_walls = 0.001;  // the largest share of the water behind the walls at once (at least 10 particles)
  } health;

  struct Output {
    std::string file;
    double every = 0.01;
    std::vector<OutputField> fields;
    // checkpoints (docs/reliability.md): every this many seconds of the simulated clock, or of the wall
    // clock (checkpoint_wall); 0: none
    double checkpoint_every = 0;
    bool checkpoint_wall = false;
  } output;
};

// |gravity|, m/s^2.
double gravity_magnitude(const Scene& s);
// The longest step the scene allows whatever the flow's speed: its cap and the body-force and viscous
// limits (fluid/time_step.hpp).
double longest_step(const Scene& s);

// Wall names per dimension, in the order low/high of each axis.
const std::vector<std::string>& wall_names(int dimension);

// Reads and validates a scene; `overrides` are "dotted.key=value" strings from --set.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
Scene load_scene_text(const std::string& text, const std::string& name,
                      const std::vector<std::string>& overrides = {});

// The resolved scene, as YAML that load_scene_text reads back to the same scene.
std::string to_yaml(const Scene& s);

}  // namespace flotsam
