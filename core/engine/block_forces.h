#pragma once
// The force law of a block of ball-ball contacts in steady state, vectorised: the second of the
// force stage's passes (World::force_blocks), after block_geometry (pair_geometry.h; issue 12).
//
// Design note. After the geometry was vectorised, the profile of the bonded lattice (bench_engine
// scene (a)) put two thirds of the step in the scalar force law: per bonded contact five
// divisions, a dozen data-dependent branches, and about thirty scalar loads and stores of the
// contact's state, one contact at a time. On most steps most contacts take the same path: the
// linear part stays closed (or stays open), the bond holds, no switching defect is carried
// (99.7 % of the updates in scene (a)). block_forces runs that path for every slot at once,
// branch-free, with the operations of contact_kernel.h in the same order, so that the result is
// the same bits (tests/core/test_block_forces.cpp checks them against the kernel), reading and
// writing the contact store's arrays (contact_store.h) with vector loads and stores. Each slot
// gets a pass:
//   open    unbonded, open and staying open: its linear forces are zeroed, it adds no force;
//   steady  the pass updated its state and computed its force and torques (fx .. tj);
//   scalar  its linear part closes or opens in this step, its bond breaks, or it carries a
//           switching defect: the pass left its state as it was, for the scalar kernel; and
//           every slot of a block more than half of whose slots are open (block_forces.cpp).
// Compiled for x86-64-v4, AVX2 and the baseline ISA, chosen at run time, without FMA (as
// block_geometry; the x86-64-v4 build: 56.2 -> 51.1 ns per particle-step at 10 k, best of 3
// interleaved runs: fewer spills of this loop's two dozen streams). Rejected: staging the state in block arrays (a copy of every field in and out,
// one at a time: measured slower than the scalar kernel); running the switching and breaking
// slots in the vector pass too (a few per step, and most of the kernel's branches).

#include <cstddef>
#include <cstdint>

#include "core/engine/contact_store.h"
#include "core/engine/pair_geometry.h"

namespace demcal {

// The contact store's arrays from contact c0 on. The state the pass updates is seen twice, as
// `in` (read) and `out` (written), at the same addresses: block_forces is compiled apart, so
// GCC cannot tell that they coincide, and it keeps `out[k] = keep ? in[k] : new` as one vector
// store; with a single pointer it turns the store of the value just loaded into a conditional
// store, and a conditional store in the loop stops the vectoriser.
struct StateArrays {
    double *fn, *fs, *fdn, *fds, *pb_fn, *pb_fs, *pb_m;
    std::uint8_t* slipping;
};
struct ContactArrays {
    const double *kn, *ks, *cn, *cs, *pb_ten, *pb_coh;
    const float* carried;
    const std::uint8_t* touching;
    const BondState* bond;
    StateArrays in, out;
    static ContactArrays of(ContactStore& s, std::size_t c0) {
        const StateArrays state{s.fn.data() + c0,    s.fs.data() + c0,    s.fdn.data() + c0,
                                s.fds.data() + c0,   s.pb_fn.data() + c0, s.pb_fs.data() + c0,
                                s.pb_m.data() + c0,  s.slipping.data() + c0};
        return {s.kn.data() + c0,     s.ks.data() + c0,      s.cn.data() + c0,       s.cs.data() + c0,
                s.pb_ten.data() + c0, s.pb_coh.data() + c0,  s.carried.data() + c0, s.touching.data() + c0,
                s.bond.data() + c0,   state,                 state};
    }
};

struct ForceBlock {
    static constexpr std::size_t capacity = GeometryBlock::capacity;
    // the pass of each slot: open 0, steady 1, scalar 2 (a double: see block_forces.cpp)
    static constexpr double open = 0.0, steady = 1.0, scalar = 2.0;
    double pass[capacity];
    // steady slots: the force on body j (minus it on body i) and the torques on i and j
    double fx[capacity], fy[capacity];  // [N]
    double ti[capacity], tj[capacity];  // [N m]
    // steady and open slots: the energy their dashpots and their slip dissipated in this step
    // (scalar slots: 0; the caller books the kernel's); the store keeps only the totals
    double de_dashpot[capacity], de_slip[capacity];  // [J]
    // the pass's own: the byte flags as 0 or 1 (touching, intact bond, no carried defect, slipping)
    double was[capacity], bonded[capacity], clean[capacity], slipping[capacity];
};

// The model constants block_forces needs (ModelConstants, contact_store.h).
struct BlockModel {
    double fric = 0.0;
    double pb_tan_fa = 0.0;
    double pb_mcf = 1.0;
    int dp_mode = 0;
    int lin_mode = 0;
};

// Advances the steady slots 0 .. n of contacts a (slot k is contact a + k) by one step, from the
// block's geometry g (block_geometry, same slots, with the same bonded_slots), and sets every
// slot's pass. bonded_slots: some slot holds an intact bond (false: none does, and the bond's
// geometry in g is not read). dashpots: false only if every slot's dashpot coefficients and
// stored dashpot forces are +-0 (ContactStore::dashpot_free); their arrays are then not read or
// written, and the results are those of the full pass but for the sign of a zero dashpot force.
void block_forces(const GeometryBlock& g, const ContactArrays& a, ForceBlock& f, std::size_t n, double dt,
                  const BlockModel& model, bool bonded_slots, bool dashpots);

}  // namespace demcal
