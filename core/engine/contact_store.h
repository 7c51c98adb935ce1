#pragma once
// Contact storage: the exchange form (PairList) and the layout the step loop streams
// (ContactStore, ball-ball contacts and their parallel bonds; issue 12).
//
// Design note.
// - PairList keeps one full ContactConfig (mixed configuration, ~150 B) and ContactState (~90 B)
//   per contact: the form a saved specimen, the ball-wall contacts and the closed-form tests use.
// - ContactStore keeps per ball-ball contact only what differs between contacts and what the
//   force loop reads: the key, a 96-byte ContactHot (the four mixed stiffness/dashpot
//   coefficients and the linear state), and apart from it the cold ContactCold (timestep
//   stiffness, released bond energy) that the loop never reads. What is the same for every
//   ball-ball contact (friction, dp_mode, lin_mode, tan of the bond friction angle, pb_mcf) is
//   the world's model (World::set_model re-mixes every contact, so they cannot differ), kept once
//   in ModelConstants. A bond's configuration and state (80 B) live in `bonds`, referenced from
//   its contact, in contact order, so an unbonded contact carries no bond bytes and a bonded
//   one reads both records front to back. The bond area 2 Rbar is not stored: 2 Rbar is exact.
// - Nothing is derived that was mixed once: the stored values are the ones the old ContactConfig
//   held, bit for bit (a stiffness derived from today's radii would differ from one mixed when a
//   genesis disk was smaller, and change results).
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

// The part read only when the timestep is recomputed, or when the energy is summed.
struct ContactCold {
    double dt_kn = 0.0;    // [N/m] normal stiffness for the timestep, incl. dashpot inflation
    double dt_ks = 0.0;    // [N/m] shear stiffness for the timestep
    double e_break = 0.0;  // [J] bond strain energy released when the bond broke
};

// A parallel bond: its configuration and state (physics.md §1.3). Kept after the bond broke
// (stiffness zeroed, strengths kept, as ContactConfig kept them) until its contact is retired.
struct BondRecord {
    double kn_area = 0.0;     // [N/m] kbar_n * Abar
    double ks_area = 0.0;     // [N/m] kbar_s * Abar
    double kn_inertia = 0.0;  // [N m/rad] kbar_n * Ibar
    double radius = 0.0;      // [m] Rbar (Abar = 2 Rbar t)
    double inertia = 0.0;     // [m^4] Ibar
    double ten = 0.0;         // [Pa] tensile strength of this bond
    double coh = 0.0;         // [Pa] cohesion of this bond
    double fn = 0.0;          // [N] bond normal force (compression-positive)
    double fs = 0.0;          // [N] bond shear force
    double m = 0.0;           // [N m] bond moment
};

class ContactStore {
public:
    std::vector<std::uint64_t> key;  // (i << 32) | j, i < j, sorted ascending
    std::vector<ContactHot> hot;
    std::vector<ContactCold> cold;
    std::vector<BondRecord> bonds;   // in the order of their contacts (repack_bonds)
    ModelConstants model;

    std::size_t size() const { return key.size(); }
    void clear() { key.clear(); hot.clear(); cold.clear(); bonds.clear(); }

    // The exchange form of contact k, as ContactConfig / ContactState held it.
    ContactConfig config(std::size_t k) const;
    ContactState state(std::size_t k) const;
    BondState bond_state(std::size_t k) const { return hot[k].bond_state; }
    // Overwrites contact k from the exchange form (a bond record is added when needed: call
    // repack_bonds() after a batch of these).
    void set(std::size_t k, const ContactConfig& cfg, const ContactState& st);
    PairList to_pair_list() const;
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
        cold[to] = cold[from];
    }
    void resize(std::size_t n) { key.resize(n); hot.resize(n); cold.resize(n); }
    void init_entry(std::size_t k, std::uint64_t pair, const ContactConfig& cfg);
    double retired_dashpot(std::size_t k) const { return hot[k].e_dashpot; }
    double retired_slip(std::size_t k) const { return hot[k].e_slip; }
    double retired_break(std::size_t k) const { return cold[k].e_break; }
};

}  // namespace demcal
