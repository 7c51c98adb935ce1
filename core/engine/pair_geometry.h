#pragma once
// Geometry and kinematics of a block of ball-ball contacts over one step: the first of the force
// stage's two passes (World::contact_forces), in a form the compiler vectorises (issue 12).
//
// Design note. The profile of the bonded lattice (bench_engine scene (a)) put half of the force
// stage in this pass, most of it waiting on the divider: per contact two square roots and three
// divisions, in scalar code one at a time. IEEE square root and division are correctly rounded in
// a vector lane as in a scalar register, so the same operations in the same order on 4 contacts
// at once give the same bits. Hence two steps per block:
//   gather_block    scalar: reads the two bodies of each contact (indexed loads, the periodic
//                   minimum image with its branches) into the block's contiguous arrays (now the
//                   tests' reference: the force stage runs gather_block_geometry, below);
//   block_geometry  branch-free arithmetic over those arrays, built for x86-64-v4 (AVX-512), for
//                   AVX2 and for the baseline ISA, chosen at run time (target_clones), all three
//                   with -ffp-contract=off (no FMA: x86-64-v4 has it), so that all give the bits
//                   of the former scalar code.
// The AVX-512 build was rejected at first (Zen 4 splits a 512-bit division into two halves, and
// the scalar force law dominated); with the force law vectorised as well (block_forces.h) it
// pays: its 32 registers hold a block's values without spills (bench_engine scene (a), 10 k
// disks, best CPU ns per particle-step of 3 interleaved runs, 2026-12-21: 54.0 -> 50.0).
// Rejected: hand-written intrinsics (the loop is short enough for the vectoriser, and one source
// serves every ISA).

#include <cstddef>
#include <cstdint>

#include "core/engine/bodies.h"
#include "core/engine/contact_model.h"
#include "core/engine/min_image.h"
#include "core/engine/neighbor_grid.h"

namespace demcal {

struct GeometryBlock {
    static constexpr std::size_t capacity = 128;
    // inputs (gather_block)
    double dx[capacity], dy[capacity];    // [m] x_j - x_i (minimum image)
    double ri[capacity], rj[capacity];    // [m] radii
    double vxi[capacity], vyi[capacity], vxj[capacity], vyj[capacity];  // [m/s]
    double wi[capacity], wj[capacity];    // [rad/s]
    // outputs (block_geometry)
    double gap[capacity];                 // [m] surface gap at the end of the step
    double nx[capacity], ny[capacity];    // unit normal from i to j ((1, 0) for coincident centres)
    double r1x[capacity], r1y[capacity];  // [m] x_c - x_i
    double d_dn[capacity];                // [m] exact change of the gap, positive when closing
    double d_ds[capacity];                // [m] shear displacement increment along t = n turned +90°
    double d_theta[capacity];             // [rad] (omega_j - omega_i) dt
    // a bond's geometry and stiffness between the two disks (bond_geometry, contact_model.h)
    double pb_radius[capacity];           // [m]
    double pb_inertia[capacity];          // [m^4]
    double pb_kn_area[capacity];          // [N/m]
    double pb_ks_area[capacity];          // [N/m]
    double pb_kn_inertia[capacity];       // [N m/rad]
};

// The bond constants block_geometry needs (the world's model).
struct BondStiffness {
    double pb_rmul = 1.0;    // [-]
    double pb_emod = 0.0;    // [Pa]
    double pb_kratio = 1.0;  // [-]
};

// Loads contacts c0 .. c0 + n (n <= capacity) of the key list into block slots 0 .. n.
inline void gather_block(const Bodies& b, const std::uint64_t* keys, std::size_t c0, std::size_t n,
                         bool periodic, double period, GeometryBlock& g) {
    for (std::size_t k = 0; k < n; ++k) {
        const std::uint32_t i = key_first(keys[c0 + k]), j = key_second(keys[c0 + k]);
        double dx = b.x[j] - b.x[i];
        if (periodic) dx = min_image(dx, period);
        g.dx[k] = dx;
        g.dy[k] = b.y[j] - b.y[i];
        g.ri[k] = b.radius[i];
        g.rj[k] = b.radius[j];
        g.vxi[k] = b.vx[i];
        g.vyi[k] = b.vy[i];
        g.vxj[k] = b.vx[j];
        g.vyj[k] = b.vy[j];
        g.wi[k] = b.omega[i];
        g.wj[k] = b.omega[j];
    }
}

// Fills the outputs of slots 0 .. n from their inputs. at_rest: a force evaluation of the current
// configuration without motion (every increment zero). bonded_slots: some slot of the block
// holds an intact bond. Then the bond geometry is filled for every slot, bonded or not (it is
// derived, not stored: contact_store.h; its two divisions and eight products cost, in vector
// lanes, a fraction of the scalar ones); otherwise it is not filled at all (an unbonded packing,
// as in genesis, does not pay for it).
void block_geometry(GeometryBlock& g, std::size_t n, double dt, bool at_rest, const BondStiffness& bond,
                    bool bonded_slots);

// gather_block, then block_geometry, in one vectorised loop (the bodies read by index: no copy of
// them through the block's input arrays; the periodic image as selects). Slots 0 .. n get the
// same bits as the two calls; dx, dy are filled, the other inputs are not. The force stage runs
// this; the two calls are its reference in the tests.
void gather_block_geometry(const Bodies& b, const std::uint64_t* keys, std::size_t c0, std::size_t n, bool periodic,
                           double period, double dt, bool at_rest, const BondStiffness& bond, bool bonded_slots,
                           GeometryBlock& g);

}  // namespace demcal
