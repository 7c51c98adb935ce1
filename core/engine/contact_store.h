#pragma once
// Contact storage: the exchange form (PairList) and the layout the step loop streams
// (ContactStore, ball-ball contacts and their parallel bonds; issue 12).
//
// Design note.
// - PairList keeps one full ContactConfig (mixed configuration, ~150 B) and ContactState (~90 B)
//   per contact: the form a saved specimen, the ball-wall contacts and the closed-form tests use.
// - ContactStore keeps per ball-ball contact only what differs between contacts and cannot be
//   derived exactly: the key and a 96-byte ContactHot (the four mixed stiffness/dashpot
//   coefficients and the linear state). What is the same for every ball-ball contact (friction,
//   modes, the bond constants) is the world's model (World::set_model re-mixes every contact, so
//   they cannot differ), kept once in ModelConstants. A bond keeps its strengths, its forces and
//   the energy it released (48 B) in `bonds`, referenced from its contact, in contact order, so
//   an unbonded contact carries no bond bytes and a bonded one reads both records front to back.
// - Derived, not stored (issue 12): a bond's geometry and stiffness are bond_geometry() of the
//   two radii, recomputed by the step loop with the expressions install_bond used, so the bits
//   are the stored ones (bonds are installed after genesis has stopped changing radii; nothing
//   changes a radius after). The timestep stiffness is dashpot_inflated(k, beta) plus the intact
//   bond's, as mixing computed it. That saved 56 B per bonded contact (80 -> 48 B per bond, and
//   the 24-byte cold record). A broken bond's timestep stiffness is now exactly the linear
//   one; it was (k + kbar A) - kbar A, which could differ in the last bit.
// - Stored, not derived: kn, ks (genesis grows radii under existing contacts: a stiffness from
//   today's radii would differ from the one mixed when a disk was smaller) and cn, cs (they
//   depend on the masses, which fixing a disk changes under existing contacts).
// - Rejected: structure of arrays for contacts (the loop is scalar and reads every field of a
//   contact: one 96-byte record is one or two cache lines, twenty arrays are twenty streams);
//   single precision for stored forces (not bit-identical); renumbering the bodies inside the
//   engine (it reorders every body's sum of contact forces; the profile puts the cost in the
//   force law, not in the force sums). Genesis numbers a large specimen's bodies along a Morton curve
//   once, when it places them (core/scenes/morton_order.h): above 16 384 disks the random
//   placement order made the partners of a contact cache misses.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/engine/contact_model.h"

namespace demcal {

// One contact between two bodies (i < j) or a body and a wall, in the exchange form.
struct PairList {
    std::vector<std::uint64_t> key;  // (i << 32) | j, sorted ascending
    std::vector<ContactConfig> config;
    std::vector<ContactState> state;
    std::size_t size() const { return key.size(); }
    void clear() { key.clear(); config.clear(); state.clear(); }
    // list maintenance (World's merge of neighbour candidates)
    bool bonded(std::size_t k) const { return state[k].bond == BondState::bonded; }
    void move_entry(std::size_t from, std::size_t to) {
        key[to] = key[from];
        config[to] = config[from];
        state[to] = state[from];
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

inline constexpr std::uint32_t no_bond = 0xffffffffu;

// The part of a ball-ball contact the force loop reads and writes every step.
struct ContactHot {
    double kn = 0.0;         // [N/m] linear normal stiffness
    double ks = 0.0;         // [N/m] linear shear stiffness
    double cn = 0.0;         // [N s/m] normal dashpot coefficient
    double cs = 0.0;         // [N s/m] shear dashpot coefficient
    double fn = 0.0;         // [N] linear normal force (>= 0, compression)
    double fs = 0.0;         // [N] linear shear force
    double fdn = 0.0;        // [N] normal dashpot force
    double fds = 0.0;        // [N] shear dashpot force
    double e_dashpot = 0.0;  // [J] energy dissipated by the dashpots (cumulative)
    double e_slip = 0.0;     // [J] energy dissipated by frictional slip (cumulative)
    float carried = 0.0f;    // [J] switching defect not yet cancelled (World::switch_corrections)
    std::uint32_t bond = no_bond;  // index into ContactStore::bonds
    BondState bond_state = BondState::none;
    bool slipping = false;
    bool touching = false;
    std::uint8_t carry_age = 0;  // switching corrections since the last switch (World::switch_corrections)
};
static_assert(sizeof(ContactHot) == 96, "the hot record is one and a half cache lines: keep the age in its padding");

// Writes a contact's linear state (the fields a kernel update changes) into its hot record,
// from the exchange form (ContactState) or the kernel's view (HotState) alike.
template <class State>
inline void store_linear_state(ContactHot& h, const State& st) {
    h.fn = st.fn;
    h.fs = st.fs;
    h.fdn = st.fdn;
    h.fds = st.fds;
    h.e_dashpot = st.e_dashpot;
    h.e_slip = st.e_slip;
    h.bond_state = st.bond;
    h.slipping = st.slipping;
    h.touching = st.touching;
}

// A parallel bond's state and strengths (physics.md §1.3); its geometry is bond_geometry() of
// the radii. Kept after the bond broke (forces zero, strengths kept, as ContactConfig kept them,
// and the strain energy it released) until its contact is retired.
struct BondRecord {
    double ten = 0.0;         // [Pa] tensile strength of this bond
    double coh = 0.0;         // [Pa] cohesion of this bond
    double fn = 0.0;          // [N] bond normal force (compression-positive)
    double fs = 0.0;          // [N] bond shear force
    double m = 0.0;           // [N m] bond moment
    double e_break = 0.0;     // [J] bond strain energy released when the bond broke
};

class ContactStore {
public:
    std::vector<std::uint64_t> key;  // (i << 32) | j, i < j, sorted ascending
    std::vector<ContactHot> hot;
    std::vector<BondRecord> bonds;   // in the order of their contacts (repack_bonds)
    ModelConstants model;

    std::size_t size() const { return key.size(); }
    void clear() { key.clear(); hot.clear(); bonds.clear(); }

    // Contact k's intact bond between disks of radii ri, rj (zero when it has none).
    BondGeometry bond_geometry(std::size_t k, double ri, double rj) const;
    // The exchange form of contact k, as ContactConfig / ContactState held it; radius: the
    // bodies' radii (the derived part of the configuration).
    ContactConfig config(std::size_t k, const std::vector<double>& radius) const;
    ContactState state(std::size_t k) const;
    BondState bond_state(std::size_t k) const { return hot[k].bond_state; }
    // Overwrites contact k from the exchange form (a bond record is added when needed: call
    // repack_bonds() after a batch of these). The derived part of cfg is not read.
    void set(std::size_t k, const ContactConfig& cfg, const ContactState& st);
    PairList to_pair_list(const std::vector<double>& radius) const;
    void assign(const PairList& list);
    // Puts the bond records in contact order and drops those no contact refers to. In place
    // when they already are in order (after a merge), through a scratch copy otherwise.
    void repack_bonds();
    std::size_t memory_bytes() const;

    // list maintenance (World's merge of neighbour candidates)
    bool bonded(std::size_t k) const { return hot[k].bond_state == BondState::bonded; }
    void move_entry(std::size_t from, std::size_t to) {
        key[to] = key[from];
        hot[to] = hot[from];
    }
    void resize(std::size_t n) { key.resize(n); hot.resize(n); }
    void init_entry(std::size_t k, std::uint64_t pair, const ContactConfig& cfg);
    double retired_dashpot(std::size_t k) const { return hot[k].e_dashpot; }
    double retired_slip(std::size_t k) const { return hot[k].e_slip; }
    double retired_break(std::size_t k) const { return hot[k].bond == no_bond ? 0.0 : bonds[hot[k].bond].e_break; }
};

}  // namespace demcal
