#include "core/engine/block_forces.h"

#include "core/engine/contact_kernel.h"

#include <cmath>

namespace demcal {

namespace {

// The stages of one slot, each the kernel's (contact_kernel.h) for a contact whose linear part
// neither closes nor opens in this step, so that its closed fraction is 1 (closed) or 0 (open),
// and whose bond, if any, holds: operand for operand, so the rounding is the same. Branches are
// selects (& and | on bools, not && and ||, which GCC keeps as control flow). Inlined into the
// vectorised loop of each build.

struct Flags {
    bool lin_absolute, dp_no_tension, dp_no_slip_shear;
};

struct LinearLane {
    double fn, fs, de_slip_closed;  // de_slip_closed: the slip energy of the step if the slot stays closed
    bool slipping;
};

// update_linear with closed = 1 (the slot stays closed), or open_linear of a slot that was open
// (nothing to book).
[[gnu::always_inline]] inline LinearLane linear_lane(bool now, double gap, double d_dn, double d_ds, double kn,
                                                     double ks, double fric, double fn_old, double fs_old,
                                                     bool lin_absolute) {
    const double closed = 1.0;
    const double fn_incremental = fn_old + kn * closed * d_dn;
    const double fn_closed = lin_absolute ? kn * (-gap) : (0.0 < fn_incremental ? fn_incremental : 0.0);
    const double dds = closed * d_ds;
    const double trial = fs_old - ks * dds;
    const double limit = fric * fn_closed;
    const bool slip = std::abs(trial) > limit;
    const double fs_closed = slip ? std::copysign(std::abs(limit), trial) : trial;  // with_sign_of
    const double de_slip_closed = slip & (ks > 0.0) ? kernel::slip_work(fs_old, fs_closed, dds, ks) : 0.0;
    const bool slipping = now & slip;
    return {now ? fn_closed : 0.0, now ? fs_closed : 0.0, de_slip_closed, slipping};
}

struct DashpotLane {
    double fdn, fds, de_dashpot;  // de_dashpot: the energy of the step
};

// update_dashpots: active = 1 for a bonded slot and for a closed one; an open unbonded one has
// none.
[[gnu::always_inline]] inline DashpotLane dashpot_lane(bool now, bool bonded, const LinearLane& lin, double d_dn,
                                                       double d_ds, double dt, double cn, double cs,
                                                       double fdn_old, double fds_old, const Flags& m) {
    const bool dashpots = bonded | now;
    const double active = 1.0;
    const double fdn_rate = active * cn * d_dn / dt;
    const double fds_rate = -active * cs * d_ds / dt;
    const double fdn_clipped = m.dp_no_tension & !bonded & (lin.fn + fdn_rate < 0.0) ? -lin.fn : fdn_rate;
    const double fds_clipped = m.dp_no_slip_shear & lin.slipping ? 0.0 : fds_rate;
    const double de_dashpot_active = 0.5 * ((fdn_old + fdn_clipped) * d_dn - (fds_old + fds_clipped) * d_ds);
    return {dashpots ? fdn_clipped : 0.0, dashpots ? fds_clipped : 0.0, dashpots ? de_dashpot_active : 0.0};
}

struct BondLane {
    double fn, fs, m;
    bool breaks;
};

// update_bond, up to its verdict (a slot whose bond breaks goes to the scalar kernel).
[[gnu::always_inline]] inline BondLane bond_lane(const GeometryBlock& g, std::size_t k, double d_dn, double d_ds,
                                                 double d_theta, double pb_fn_old, double pb_fs_old,
                                                 double pb_m_old, double ten, double coh, double tan_fa,
                                                 double mcf) {
    const double pb_fn = pb_fn_old + g.pb_kn_area[k] * d_dn;
    const double pb_fs = pb_fs_old - g.pb_ks_area[k] * d_ds;
    const double pb_m = pb_m_old - g.pb_kn_inertia[k] * d_theta;
    const double radius = g.pb_radius[k];
    const double area = 2.0 * radius;
    const double sigma = -pb_fn / area + mcf * std::abs(pb_m) * radius / g.pb_inertia[k];
    const double sigma_axial = -pb_fn / area;
    const double tau_c = coh - sigma_axial * tan_fa;
    const bool breaks = (sigma >= ten) | (std::abs(pb_fs) / area >= tau_c);
    return {pb_fn, pb_fs, pb_m, breaks};
}

// The byte flags as doubles: a byte in the main loop makes GCC vectorise it 32 lanes wide
// (8 registers per double), and it spilled most of its values to the stack.
void widen_flags(const ContactArrays& c, ForceBlock& f, std::size_t n) {
#pragma omp simd
    for (std::size_t k = 0; k < n; ++k) {
        f.was[k] = c.touching[k] != 0 ? 1.0 : 0.0;
        f.bonded[k] = c.bond[k] == BondState::bonded ? 1.0 : 0.0;
        f.clean[k] = c.carried[k] == 0.0f ? 1.0 : 0.0;
        f.slipping[k] = c.in.slipping[k] != 0 ? 1.0 : 0.0;
    }
}

// A block mostly of open slots (unbonded candidates out of contact: 80 % of the neighbour list
// of bench_engine's relaxing packing (c)) is cheaper on the scalar path, which skips them with
// one test each, than in this pass, which computes every slot (scene (c), 10 k disks, 1 thread:
// 52.6 ns per particle-step without this test, 42-43 with it at shares 0.3-0.9 of open slots;
// the last engine without the pass: 40.7).
bool mostly_open(const GeometryBlock& g, const ForceBlock& f, std::size_t n) {
    std::size_t open_slots = 0;
    for (std::size_t k = 0; k < n; ++k) open_slots += (g.gap[k] > 0.0) & (f.bonded[k] == 0.0) & (f.was[k] == 0.0);
    return 2 * open_slots > n;
}

// The pass over every slot of a block that is not mostly open (block_forces). Bonds: some slot
// holds an intact bond; without one (an unbonded packing: genesis, scene (c)) the bond's lane and
// its five arrays are left out. Dashpots: some contact may have a dashpot coefficient or force;
// without (a model with beta_n = beta_s = 0 whose stored dashpot forces are zero: genesis, the
// static tests) the dashpot's lane and its five arrays are left out: its forces would be +-0 and
// its energy unchanged. Inlined into each build of block_forces.
template <bool Bonds, bool Dashpots>
[[gnu::always_inline]] inline void slot_pass(const GeometryBlock& g, const ContactArrays& c, ForceBlock& f,
                                             std::size_t n, double dt, const Flags& m, double fric, double tan_fa,
                                             double mcf) {
#pragma omp simd
    for (std::size_t k = 0; k < n; ++k) {
        const double gap = g.gap[k], d_dn = g.d_dn[k], d_ds = g.d_ds[k], d_theta = g.d_theta[k];
        const bool now = gap <= 0.0;
        const bool was = f.was[k] != 0.0;
        const bool bonded = f.bonded[k] != 0.0;
        const bool open = (gap > 0.0) & !bonded & !was;  // World::force_blocks' skip
        const double fn_old = c.in.fn[k], fs_old = c.in.fs[k];

        const LinearLane lin = linear_lane(now, gap, d_dn, d_ds, c.kn[k], c.ks[k], fric, fn_old, fs_old, m.lin_absolute);
        // without dashpots (Dashpots false) their forces are +0 and their state is not read or
        // written (the full lane would store +-0 and book +-0)
        DashpotLane dp{0.0, 0.0, 0.0};
        double fdn_old = 0.0, fds_old = 0.0;
        if constexpr (Dashpots) {
            fdn_old = c.in.fdn[k];
            fds_old = c.in.fds[k];
            dp = dashpot_lane(now, bonded, lin, d_dn, d_ds, dt, c.cn[k], c.cs[k], fdn_old, fds_old, m);
        }
        // without a bonded slot in the block (Bonds false) the bond's terms are zero and its state
        // is not read or written
        BondLane pb{0.0, 0.0, 0.0, false};
        double pb_fn_old = 0.0, pb_fs_old = 0.0, pb_m_old = 0.0;
        if constexpr (Bonds) {
            pb_fn_old = c.in.pb_fn[k];
            pb_fs_old = c.in.pb_fs[k];
            pb_m_old = c.in.pb_m[k];
            pb = bond_lane(g, k, d_dn, d_ds, d_theta, pb_fn_old, pb_fs_old, pb_m_old, c.pb_ten[k], c.pb_coh[k],
                           tan_fa, mcf);
        }
        const double bfn = bonded ? pb.fn : 0.0, bfs = bonded ? pb.fs : 0.0, bm = bonded ? pb.m : 0.0;

        // the resultant along n and t, then World::force_blocks' force and torques
        const double r_fn = lin.fn + dp.fdn + bfn;
        const double r_fs = lin.fs + dp.fds + bfs;
        const double nx = g.nx[k], ny = g.ny[k];
        const double fx = nx * r_fn + -ny * r_fs;
        const double fy = ny * r_fn + nx * r_fs;
        const double r1x = g.r1x[k], r1y = g.r1y[k];
        const double r2x = r1x - g.dx[k], r2y = r1y - g.dy[k];

        // An open slot's values above are World::force_blocks' skip (linear forces zero, no energy,
        // the bond as it was): it is written like a steady one. A scalar slot keeps its state.
        const bool steady = !open & (now == was) & !(bonded & pb.breaks) & (f.clean[k] != 0.0);
        const bool write = steady | open;
        const bool slipping_old = f.slipping[k] != 0.0;
        c.out.fn[k] = write ? lin.fn : fn_old;
        c.out.fs[k] = write ? lin.fs : fs_old;
        f.slipping[k] = (write ? lin.slipping : slipping_old) ? 1.0 : 0.0;
        f.de_slip[k] = write & now ? lin.de_slip_closed : 0.0;
        f.de_dashpot[k] = write ? dp.de_dashpot : 0.0;
        if constexpr (Dashpots) {
            c.out.fdn[k] = write ? dp.fdn : fdn_old;
            c.out.fds[k] = write ? dp.fds : fds_old;
        }
        if constexpr (Bonds) {
            c.out.pb_fn[k] = write & bonded ? pb.fn : pb_fn_old;
            c.out.pb_fs[k] = write & bonded ? pb.fs : pb_fs_old;
            c.out.pb_m[k] = write & bonded ? pb.m : pb_m_old;
        }
        f.fx[k] = fx;
        f.fy[k] = fy;
        f.ti[k] = -(r1x * fy - r1y * fx) - bm;
        f.tj[k] = (r2x * fy - r2y * fx) + bm;
        f.pass[k] = open ? 0.0 : steady ? 1.0 : 2.0;
    }
}

}  // namespace

// Compiled with -fno-math-errno -fno-trapping-math, as pair_geometry.cpp: every lane computes
// both sides of each select (a discarded lane may divide by zero), and the values are those of
// the scalar kernel.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#endif
void block_forces(const GeometryBlock& g, const ContactArrays& a, ForceBlock& f, std::size_t n, double dt,
                  const BlockModel& model, bool bonded_slots, bool dashpots) {
    const Flags m{model.lin_mode == 0, (model.dp_mode & 1) != 0, (model.dp_mode & 2) != 0};
    const double fric = model.fric, tan_fa = model.pb_tan_fa, mcf = model.pb_mcf;
    const ContactArrays c = a;  // locals: the stores below cannot change the pointers
    widen_flags(c, f, n);
    if (mostly_open(g, f, n)) {
        for (std::size_t k = 0; k < n; ++k) f.pass[k] = ForceBlock::scalar;
        return;
    }
    if (bonded_slots && dashpots)
        slot_pass<true, true>(g, c, f, n, dt, m, fric, tan_fa, mcf);
    else if (bonded_slots)
        slot_pass<true, false>(g, c, f, n, dt, m, fric, tan_fa, mcf);
    else if (dashpots)
        slot_pass<false, true>(g, c, f, n, dt, m, fric, tan_fa, mcf);
    else
        slot_pass<false, false>(g, c, f, n, dt, m, fric, tan_fa, mcf);
#pragma omp simd
    for (std::size_t k = 0; k < n; ++k) c.out.slipping[k] = f.slipping[k] != 0.0 ? 1 : 0;
}

}  // namespace demcal
