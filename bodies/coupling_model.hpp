// How a body meets the water (docs/coupling.md). bullet: under ISPH a free body is solved in the
// projection, else the strongly coupled shell; bullet_shell: the shell always; bullet_explicit: the
// water's force handed to Bullet once a step; koshizuka_oka: the passive solid, moved by its particles'
// rigid motion; obstacle: fixed, a wall of particles and a static Bullet shape.
#pragma once

namespace flotsam {

enum class CouplingModel { bullet, bullet_explicit, bullet_shell, koshizuka_oka, obstacle };

// How one body of a run meets the water, resolved from its CouplingModel and the run (RigidBodies'
// constructor, from src/body_inputs.cpp's choice of the projection): each is one coupling of
// src/models/couplings/, registered by this value (src/models/coupling.cpp).
//   strong_shell:   a shell of boundary particles, sub-iterated with the pressure solve;
//   explicit_shell: the same, its force handed to Bullet once a step;
//   projected:      filled, solved as fluid of its density in the projection, stepped by Bullet;
//   passive_solid:  filled the same way, then moved by its particles' rigid motion (no Bullet body);
//   obstacle:       fixed, a wall of particles and a static Bullet shape.
enum class BodyCoupling { strong_shell, explicit_shell, projected, passive_solid, obstacle };

// Its particles are fluid to the projection (kinds rigid and solid), not a shell.
inline bool filled(BodyCoupling c) { return c == BodyCoupling::projected || c == BodyCoupling::passive_solid; }

}  // namespace flotsam
