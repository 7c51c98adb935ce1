#pragma once
// The per-body stages of a step over a range of bodies, written so that the compiler vectorises
// them (World::integrate and World::damping call them on each thread's range).
//
// Why: as plain loops with a branch per degree of freedom (fixed or free) they did not vectorise
// (conditional stores, a byte flag beside doubles), and they were a sixth of the paper's UCS step
// and of genesis. Here each chunk's flags are widened to doubles first (a byte array in the loop
// makes it 32 or 64 lanes wide, and it spills), every value is computed and the kept one
// selected, and a fixed degree of freedom stores back the value it had. The operations are the
// scalar loop's, in its order, without fused multiply-adds (the file's flags, core/CMakeLists.txt),
// so the bits are the same.

#include <cstddef>

#include "core/engine/bodies.h"

namespace demcal {

// The leapfrog update of bodies [i0, i1) of a non-periodic world over dt [s]: velocities of the
// free degrees of freedom from the forces (contact + local damping), then positions (the
// rotation angle is not kept: nothing reads it, and the bond moments use the increments
// omega dt). Returns the largest squared displacement [m^2] of those bodies since the last
// neighbour-list build (0 for an empty range). The forces it used (fx, fy, torque) are left at +0:
// the next force stage adds its terms to them, and clearing them here, in each thread's range,
// spares that stage a serial pass over three arrays (1.6 % of a 31 400-disk genesis).
// `undamped`: the caller knows every local-damping term (dfx, dfy, dtorque) is +0 (World::damping
// skipped its stage); the loop then adds the literal +0.0 instead of loading three arrays, which
// is the same sum bit for bit (x + +0.0 is x + dfx for dfx = +0, signed zeros included).
double verlet_bodies(Bodies& b, std::size_t i0, std::size_t i1, double dt, bool undamped = false);

// The same for a world periodic along x over [lo, lo + period) [m]: each new x that leaves it
// wraps back (x - period floor((x - lo) / period)), and the displacement along x is the minimum
// image (min_image.h), as the scalar loop of World::integrate did, bit for bit.
double verlet_bodies_periodic(Bodies& b, std::size_t i0, std::size_t i1, double dt, double lo, double period,
                              bool undamped = false);

// Local damping of bodies [i0, i1) (physics.md section 2): F_loc = -alpha |F| sign(v) per free
// degree of freedom, and the energy it takes over the centred step dt v^n.
void damp_bodies(Bodies& b, std::size_t i0, std::size_t i1, double dt);

}  // namespace demcal
