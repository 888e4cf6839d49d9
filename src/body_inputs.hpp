// The scene's bodies and obstacles as the engine's inputs (bodies/rigid_bodies.hpp), and the solids they
// make where the run starts, checked for overlaps before anything else is built.
#pragma once
#include <vector>

#include "rigid_bodies.hpp"
#include "scene.hpp"

namespace flotsam {

template <int Dim>
RigidBodyInput rigid_body_input(const BodySpec& b);
// Whether a body is solved as fluid of its density in the projection, filled with particles: a
// koshizuka-oka body, and under ISPH a free bullet body (RigidBodyInput::projected).
bool solved_in_projection(const Scene& s, const BodySpec& b);
// The bodies, then the obstacles (which keep the indices after the bodies')
template <int Dim>
std::vector<RigidBodyInput> rigid_body_inputs(const Scene& s);

// Throws a SceneError naming the two solids, the depth and the key to change if bodies, obstacles or the
// tank's walls overlap at the start by more than a quarter of the spacing, unless one lists the other
// in its `overlaps`. Walls are checked where the tank stands at rest (not a tank that starts turned).
template <int Dim>
void require_no_overlaps(const Scene& s);

}  // namespace flotsam
