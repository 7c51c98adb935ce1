#pragma once
// Contact storage: the exchange form (PairList) and the layout the step loop streams
// (ContactStore, ball-ball contacts and their parallel bonds; issue 12).
//
// Design note.
// - PairList keeps one full ContactConfig (mixed configuration, ~150 B) and ContactState (~90 B)
//   per contact: the form a saved specimen, the ball-wall contacts and the closed-form tests use.
// - ContactStore keeps per ball-ball contact only what differs between contacts and cannot be
//   derived exactly, as structure of arrays (issue 12): the key, the four mixed stiffness and
//   dashpot coefficients, the linear state, and the bond's strengths and forces (zero while
//   never bonded): 120 B. What is the same for every ball-ball contact (friction, modes, the
//   bond constants) is the world's model (World::set_model re-mixes every contact, so they
//   cannot differ), kept once in ModelConstants.
// - The energies the contacts dissipate (dashpots, slip, broken bonds) are totals over the
//   store, not per contact: the ledger only ever needs their sum, and a per-contact running sum
//   was 24 B per contact, 16 of them read and written by every step (scene (a), 100 k disks, 1
//   thread: 1.57 -> 1.70e7 particle-steps/s without that traffic, 4 interleaved rounds,
//   2026-12-22; 656 -> 585 B per disk). The force stage books each block's energy per step,
//   and the blocks are added in block order (World::join_force_stage), so the totals do not
//   depend on the thread count. The exchange form's per-contact energies are booked by assign() and are zero in
//   state(): a specimen carries its contacts' forces, not their history of dissipation.
// - Why arrays: the force law runs vectorised over a block of contacts (block_forces.h), and
//   reads and writes these arrays with vector loads and stores. With one 96-byte record per
//   contact (and a 48-byte bond record behind an index) the pass had to copy every field into
//   the block and back one at a time: it was then slower than the scalar kernel (the step is
//   bound by its scalar loads and stores, not by its arithmetic; measured 2026-12-21: -5 % at
//   10 k disks, -15 % at 100 k). The bond's fields are per contact, not behind an index, for
//   the same reason; an unbonded contact carries 48 zero bytes.
// - Derived, not stored: a bond's geometry and stiffness are bond_geometry() of the two radii,
//   recomputed by the step loop with the expressions install_bond used, so the bits are the
//   stored ones (bonds are installed after genesis has stopped changing radii; nothing changes a
//   radius after). The timestep stiffness is dashpot_inflated(k, beta) plus the intact bond's,
//   as mixing computed it. A broken bond's timestep stiffness is exactly the linear one.
// - Stored, not derived: kn, ks (genesis grows radii under existing contacts: a stiffness from
//   today's radii would differ from the one mixed when a disk was smaller) and cn, cs (they
//   depend on the masses, which fixing a disk changes under existing contacts).
// - Rejected: single precision for stored forces (not bit-identical); renumbering the bodies
//   inside the engine (it reorders every body's sum of contact forces). Genesis numbers a large
//   specimen's bodies along a Morton curve once, when it places them
//   (core/scenes/morton_order.h): above 16 384 disks the random placement order made the
//   partners of a contact cache misses.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/engine/contact_model.h"

namespace demcal {

// A planned move of a list entry (World::merge_candidates): entry `from` to slot `to`.
struct EntryMove {
    std::uint32_t from, to;
};

// Carries out the moves in their order on one array.
template <class Vector>
inline void apply_moves(Vector& v, const std::vector<EntryMove>& moves) {
    for (const EntryMove& m : moves) v[m.to] = v[m.from];
}

// One contact between two bodies (i < j) or a body and a wall, in the exchange form.
struct PairList {
    std::vector<std::uint64_t> key;  // (i << 32) | j, sorted ascending
    std::vector<ContactConfig> config;
    std::vector<ContactState> state;
    std::size_t size() const { return key.size(); }
    void clear() { key.clear(); config.clear(); state.clear(); }
    // list maintenance (World's merge of neighbour candidates)
    bool bonded(std::size_t k) const { return state[k].bond == BondState::bonded; }
    void move_entries(const std::vector<EntryMove>& moves, int /*threads: a wall list is short*/ = 1) {
        apply_moves(key, moves);
        apply_moves(config, moves);
        apply_moves(state, moves);
    }
    void resize(std::size_t n) { key.resize(n); config.resize(n); state.resize(n); }
    void init_entry(std::size_t k, std::uint64_t pair, const ContactConfig& cfg) {
        key[k] = pair;
        config[k] = cfg;
        state[k] = ContactState{};
    }
    double retired_dashpot(std::size_t k) const { return state[k].e_dashpot; }
    double retired_slip(std::size_t k) const { return state[k].e_slip; }
    double retired_break(std::size_t k) const { return state[k].e_break; }
};

// A running sum that keeps its rounding error (Neumaier's compensated sum). The store's totals
// add a block's energy on every step of a run: a plain sum loses what a step adds once the total
// is large (a specimen's settling books many orders of magnitude more than a wave run).
class RunningSum {
public:
    void add(double x) {
        const double t = sum_ + x;
        error_ += std::abs(sum_) >= std::abs(x) ? (sum_ - t) + x : (x - t) + sum_;
        sum_ = t;
    }
    double value() const { return sum_ + error_; }

private:
    double sum_ = 0.0, error_ = 0.0;
};

// The energy some contacts dissipated in one step.
struct StepEnergy {
    double dashpot = 0.0, slip = 0.0, bond_break = 0.0;  // [J]
};

struct DissipatedEnergy {
    RunningSum dashpot, slip, bond_break;  // [J]
    void add(const StepEnergy& e) {
        dashpot.add(e.dashpot);
        slip.add(e.slip);
        bond_break.add(e.bond_break);
    }
};

// What every ball-ball contact shares: the world's model.
struct ModelConstants {
    double fric = 0.0;          // [-]
    double dp_nratio = 0.0;     // [-] beta_n (timestep stiffness)
    double dp_sratio = 0.0;     // [-] beta_s
    double pb_rmul = 1.0;       // [-] bond radius multiplier
    double pb_emod = 0.0;       // [Pa] bond effective modulus
    double pb_kratio = 1.0;     // [-]
    double pb_tan_fa = 0.0;     // [-] tan(bond friction angle)
    double pb_mcf = 1.0;        // [-]
    std::uint8_t dp_mode = 0;
    std::uint8_t lin_mode = 0;
    static ModelConstants of(const ContactModelDef& model);
};

class ContactStore {
public:
    std::vector<std::uint64_t> key;  // (i << 32) | j, i < j, sorted ascending
    // the linear part
    std::vector<double> kn, ks;             // [N/m] normal and shear stiffness
    std::vector<double> cn, cs;             // [N s/m] normal and shear dashpot coefficients
    std::vector<double> fn, fs;             // [N] linear normal (>= 0, compression) and shear force
    std::vector<double> fdn, fds;           // [N] normal and shear dashpot force
    std::vector<float> carried;     // [J] switching defect not yet cancelled (World::switch_corrections)
    std::vector<std::uint8_t> carry_age;  // switching corrections since the last switch (ditto)
    std::vector<std::uint8_t> slipping, touching;  // 0 or 1
    std::vector<BondState> bond;
    // the parallel bond (physics.md §1.3): zero while never bonded; a broken bond keeps its
    // strengths (forces zero) until its contact is retired
    std::vector<double> pb_ten, pb_coh;      // [Pa] tensile strength, cohesion
    std::vector<double> pb_fn, pb_fs, pb_m;  // [N], [N], [N m] bond forces and moment
    ModelConstants model;
    // [J] dissipated by the store's contacts since assign() (those retired or cleared since
    // included): by the dashpots, by frictional slip, and the strain energy of the bonds that broke
    DissipatedEnergy dissipated;

    // f(array) for every per-contact array (resize, move, insert, memory)
    template <class F>
    void for_each_array(F&& f) { each_array(*this, f); }
    template <class F>
    void for_each_array(F&& f) const { each_array(*this, f); }

    std::size_t size() const { return key.size(); }
    // Removes every contact; what they dissipated stays in `dissipated`.
    void clear() {
        for_each_array([](auto& v) { v.clear(); });
        dashpot_free_ = true;
        dashpot_rescan_due_ = false;
    }

    // Contact k's intact bond between disks of radii ri, rj (zero when it has none).
    BondGeometry bond_geometry(std::size_t k, double ri, double rj) const;
    // The exchange form of contact k, as ContactConfig / ContactState held it; radius: the
    // bodies' radii (the derived part of the configuration).
    ContactConfig config(std::size_t k, const std::vector<double>& radius) const;
    // Its energies (e_dashpot, e_slip, e_break) are zero: the store keeps only their totals.
    ContactState state(std::size_t k) const;
    BondState bond_state(std::size_t k) const { return bond[k]; }
    // Overwrites contact k from the exchange form. The derived part of cfg and the energies of st
    // are not read.
    void set(std::size_t k, const ContactConfig& cfg, const ContactState& st);
    PairList to_pair_list(const std::vector<double>& radius) const;
    // Replaces every contact and the totals: `dissipated` becomes the sum of the list's energies.
    void assign(const PairList& list);
    std::size_t memory_bytes() const;

    // list maintenance (World's merge of neighbour candidates)
    bool bonded(std::size_t k) const { return bond[k] == BondState::bonded; }
    // The moves on every array; on `threads` threads (each its share of the arrays: the same
    // moves on each) when there are many of them.
    void move_entries(const std::vector<EntryMove>& moves, int threads = 1);
    void resize(std::size_t n) { for_each_array([&](auto& v) { v.resize(n); }); }
    // A blank entry at position k (the ones after it move up by one): fill it with init_entry.
    void insert_entry(std::size_t k) {
        for_each_array([&](auto& v) { v.insert(v.begin() + static_cast<long>(k), {}); });
    }
    void init_entry(std::size_t k, std::uint64_t pair, const ContactConfig& cfg);
    // A retired contact's energies are in the totals already (World::accumulate_retired).
    double retired_dashpot(std::size_t) const { return 0.0; }
    double retired_slip(std::size_t) const { return 0.0; }
    double retired_break(std::size_t) const { return 0.0; }

    // Whether every contact's cn, cs, fdn and fds are +-0 (a model without dashpots, once its
    // stored dashpot forces are zero): the force stage may then leave the dashpot out
    // (block_forces). Kept by set() (a non-zero value clears it) and by rescan_dashpots(); the
    // force stage keeps it true (a zero coefficient gives a +-0 force), and so do the moves,
    // inserts and resizes (they copy stored values or add zeros).
    bool dashpot_free() const { return dashpot_free_; }
    // A set() since the last rescan stored a non-zero dashpot coefficient or force, or overwrote
    // values while dashpot_free() was false.
    bool dashpot_rescan_due() const { return dashpot_rescan_due_; }
    // Sets dashpot_free() from the arrays (a scan that stops at the first non-zero value).
    void rescan_dashpots();

private:
    bool dashpot_free_ = true;
    bool dashpot_rescan_due_ = false;

    // the one list of the arrays, for both constnesses
    template <class Self, class F>
    static void each_array(Self& s, F& f) {
        f(s.key), f(s.kn), f(s.ks), f(s.cn), f(s.cs), f(s.fn), f(s.fs), f(s.fdn), f(s.fds);
        f(s.carried), f(s.carry_age), f(s.slipping), f(s.touching), f(s.bond);
        f(s.pb_ten), f(s.pb_coh), f(s.pb_fn), f(s.pb_fs), f(s.pb_m);
    }
};

}  // namespace demcal
