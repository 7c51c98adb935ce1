#pragma once
// The contact force law as one inline kernel (physics.md §1), shared by every caller.
//
// Design note. The kernel is a template over the configuration and state it reads, so that the
// same source, and therefore the same floating-point operations in the same order, serves
//   - update_contact(ContactConfig, ContactState, ...), the plain-struct form the closed-form
//     tests and the ball-wall contacts call, and
//   - World's ball-ball loop, which keeps its contacts as structure of arrays
//     (contact_store.h) and hands the kernel small local views of one contact, for the contacts
//     the vectorised pass (block_forces.h, the same operations written branch-free) leaves to it.
// A type used as Cfg provides kn, ks, cn, cs, fric, dp_mode, lin_mode and the pb_* members of
// ContactConfig; as St, the members of ContactState except `carried`. The kernel reads a bond
// member only when the contact is bonded, so a view may leave them unset for an unbonded one.
// Being inline in the loop (instead of a call into another translation unit) removes the
// spills of the kinematics and the result through memory that the profile showed; it does
// not change one bit of the arithmetic (tests/core/test_determinism.cpp, the recorded hash).
// Rejected: a function-pointer or virtual table per contact model (two models, a branch is
// cheaper), and reciprocals to save divisions: not bit-identical, and tried (201f20e, reverted):
// 1/dist for the normal, 1/dt for the dashpots and one 1/R for the bond's stresses took five of
// a bonded slot's twelve divisions and gave 4-5 % on bench_engine's scene (a), but the normal's
// changed every packing genesis makes, and so every result of a given seed.

#include <algorithm>
#include <cmath>

#include "core/engine/contact_model.h"

namespace demcal::kernel {

template <class Cfg, class St>
inline double bond_tensile_stress(const Cfg& cfg, const St& st) {
    return -st.pb_fn / cfg.pb_area + cfg.pb_mcf * std::abs(st.pb_m) * cfg.pb_radius / cfg.pb_inertia;
}

template <class Cfg, class St>
inline double bond_shear_stress(const Cfg& cfg, const St& st) {
    return std::abs(st.pb_fs) / cfg.pb_area;
}

template <class Cfg, class St>
inline double bond_strain_energy(const Cfg& cfg, const St& st) {
    if (st.bond != BondState::bonded) return 0.0;
    return 0.5 * st.pb_fn * st.pb_fn / cfg.pb_kn_area + 0.5 * st.pb_fs * st.pb_fs / cfg.pb_ks_area +
           0.5 * st.pb_m * st.pb_m / cfg.pb_kn_inertia;
}

template <class Cfg, class St>
inline double linear_strain_energy(const Cfg& cfg, const St& st) {
    double e = 0.0;
    if (cfg.kn > 0.0) e += 0.5 * st.fn * st.fn / cfg.kn;
    if (cfg.ks > 0.0) e += 0.5 * st.fs * st.fs / cfg.ks;
    return e;
}

// std::copysign(x, y), bit for bit (NaNs included: abs clears the sign, minus sets it). Written
// as a select because GCC builds copysign from packed masks: with x spilled to the stack, its
// 16-byte mask load from the 8-byte slot could not be forwarded from the store and stalled; in
// the frictionless genesis packings, where every touching contact slips, a third of the force
// loop's samples sat on it (perf, issue 12).
inline double with_sign_of(double x, double y) { return std::signbit(y) ? -std::abs(x) : std::abs(x); }

// Fraction of this step during which the linear part was closed. The gap moved from
// gap + d_dn to gap over the step; on the step on which it closes (or opens) only the part of the
// step after (or before) it crossed zero loads the linear springs and dashpots. On the closing
// step this is PFC's activation correction overlap/|d_dn| [S9]; the opening step is its mirror.
template <class St>
inline double closed_fraction(const St& st, const ContactKinematics& kin) {
    const bool now = kin.gap <= 0.0;
    if (now == st.touching || kin.d_dn == 0.0) return now ? 1.0 : 0.0;
    const double f = now ? -kin.gap / kin.d_dn              // closing: d_dn > 0
                         : (kin.gap + kin.d_dn) / kin.d_dn;  // opening: d_dn < 0
    return std::clamp(f, 0.0, 1.0);
}

// The linear part opens. Its normal force is zero at a positive gap in both lin_modes. Its shear
// force is bounded by fric * fn, which goes to zero as the surfaces part, so in the continuous
// limit the spring has slipped its energy away by then: what is left is booked as slip, so that
// the ledger closes.
template <class Cfg, class St>
inline void open_linear(const Cfg& cfg, St& st) {
    if (st.touching && cfg.ks > 0.0) st.e_slip += 0.5 * st.fs * st.fs / cfg.ks;
    st.fn = st.fs = 0.0;
    st.slipping = false;
    st.touching = false;
}

// The energy a slipping shear spring dissipates in a step: the work done on it minus the change
// of its stored energy (update_linear; World books the vectorised pass's with it too).
inline double slip_work(double fs_old, double fs_new, double d_ds, double ks) {
    return -0.5 * (fs_old + fs_new) * d_ds - (fs_new * fs_new - fs_old * fs_old) / (2.0 * ks);
}

// Linear component of a closed contact: no tension, Coulomb friction (physics.md §1.1). The
// increments are scaled by the closed fraction of the step.
template <class Cfg, class St>
inline void update_linear(const Cfg& cfg, St& st, const ContactKinematics& kin, double closed) {
    if (cfg.lin_mode == 0) {
        st.fn = cfg.kn * (-kin.gap);
    } else {
        st.fn = std::max(0.0, st.fn + cfg.kn * closed * kin.d_dn);
    }
    const double d_ds = closed * kin.d_ds;
    const double fs_old = st.fs;
    const double trial = fs_old - cfg.ks * d_ds;
    const double limit = cfg.fric * st.fn;
    if (std::abs(trial) > limit) {
        st.fs = with_sign_of(limit, trial);
        st.slipping = true;
        if (cfg.ks > 0.0) st.e_slip += slip_work(fs_old, st.fs, d_ds, cfg.ks);
    } else {
        st.fs = trial;
        st.slipping = false;
    }
    st.touching = true;
}

// Dashpots act while the contact is active (closed or bonded), on the step's mean relative
// velocity delta/dt (physics.md §1.2); an unbonded contact's dashpots only over the closed
// fraction of the step. Energy: each force works over the centred displacement in the
// leapfrog's energy (World::energy), i.e. the trapezoid of the old and new force over this
// step's increment; that is what makes the ledger close to round-off at beta > 0 too.
template <class Cfg, class St>
inline void update_dashpots(const Cfg& cfg, St& st, const ContactKinematics& kin, double active, bool bonded) {
    const double fdn_old = st.fdn, fds_old = st.fds;
    st.fdn = active * cfg.cn * kin.d_dn / kin.dt;
    st.fds = -active * cfg.cs * kin.d_ds / kin.dt;
    if ((cfg.dp_mode & 1) && !bonded && st.fn + st.fdn < 0.0) st.fdn = -st.fn;
    if ((cfg.dp_mode & 2) && st.slipping) st.fds = 0.0;
    st.e_dashpot += 0.5 * ((fdn_old + st.fdn) * kin.d_dn - (fds_old + st.fds) * kin.d_ds);
}

// Parallel bond: incremental update, then strength checks (physics.md §1.3). With d_dn the exact
// change of the gap, the normal force is kbar_n Abar times the total stretch since installation.
template <class Cfg, class St>
inline bool update_bond(const Cfg& cfg, St& st, const ContactKinematics& kin) {
    st.pb_fn += cfg.pb_kn_area * kin.d_dn;
    st.pb_fs -= cfg.pb_ks_area * kin.d_ds;
    st.pb_m -= cfg.pb_kn_inertia * kin.d_theta;
    const double sigma = bond_tensile_stress(cfg, st);
    BondState broken = BondState::bonded;
    if (sigma >= cfg.pb_ten) {
        broken = BondState::broken_tension;
    } else {
        const double sigma_axial = -st.pb_fn / cfg.pb_area;  // tension-positive, no moment
        const double tau_c = cfg.pb_coh - sigma_axial * cfg.pb_tan_fa;
        if (bond_shear_stress(cfg, st) >= tau_c) broken = BondState::broken_shear;
    }
    if (broken == BondState::bonded) return false;
    st.e_break += bond_strain_energy(cfg, st);
    st.pb_fn = st.pb_fs = st.pb_m = 0.0;
    st.bond = broken;
    return true;
}

// Advances one contact by one step: reads cfg and kin, updates st.
template <class Cfg, class St>
inline ContactResultant update_contact(const Cfg& cfg, St& st, const ContactKinematics& kin) {
    const bool bonded = st.bond == BondState::bonded;
    const bool touching = kin.gap <= 0.0;
    const double closed = closed_fraction(st, kin);
    ContactResultant out;
    if (touching) {
        update_linear(cfg, st, kin, closed);
    } else {
        open_linear(cfg, st);
        if (!bonded && closed == 0.0) {
            st.fdn = st.fds = 0.0;
            return out;
        }
    }
    update_dashpots(cfg, st, kin, bonded ? 1.0 : closed, bonded);
    if (bonded) out.broke = update_bond(cfg, st, kin);

    out.fn = st.fn + st.fdn + st.pb_fn;
    out.fs = st.fs + st.fds + st.pb_fs;
    out.moment = st.pb_m;
    return out;
}

}  // namespace demcal::kernel
