// How a body meets the water (docs/coupling.md). bullet: under ISPH a free body is solved in the
// projection, else the strongly coupled shell; bullet_shell: the shell always; bullet_explicit: the
// water's force handed to Bullet once a step; koshizuka_oka: the passive solid, moved by its particles'
// rigid motion; obstacle: fixed, a wall of particles and a static Bullet shape.
#pragma once

namespace flotsam {

enum class CouplingModel { bullet, bullet_explicit, bullet_shell, koshizuka_oka, obstacle };

}  // namespace flotsam
