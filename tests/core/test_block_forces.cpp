// block_forces (core/engine/block_forces.h, vectorised) against the scalar kernel it stands in for
// (contact_kernel.h through update_contact), bit for bit, over random contacts in every regime:
// closed and open, closing and opening, slipping, bonded (holding and breaking), broken, with a
// carried switching defect, in every lin_mode and dp_mode. A steady slot must hold the kernel's
// state and force; a scalar slot must be exactly one the kernel switches, breaks or that carries
// a defect, and keep its state untouched; an open slot is World::force_blocks' skip; a block
// more than half of whose slots are open is left to the scalar path whole.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "core/engine/block_forces.h"
#include "core/engine/vec2.h"

using namespace demcal;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

const BondStiffness bond{0.9, 55e9, 1.7};

// One block of random contacts in a store, with the geometry block_geometry gives them.
struct Case {
    ContactStore store;
    GeometryBlock geo;
    BlockModel model;
    double dt = 1e-7;
};

void fill(Case& c, std::mt19937_64& rng, int lin_mode, int dp_mode) {
    constexpr std::size_t n = GeometryBlock::capacity;
    std::uniform_real_distribution<double> u(0.0, 1.0), sym(-1.0, 1.0);
    GeometryBlock& g = c.geo;
    for (std::size_t k = 0; k < n; ++k) {
        g.ri[k] = 1e-3 * (0.5 + u(rng));
        g.rj[k] = 1e-3 * (0.5 + u(rng));
        // centre distances from 2 % overlap to 2 % gap: both signs of the gap
        const double dist = (g.ri[k] + g.rj[k]) * (1.0 + 0.02 * sym(rng));
        const double phi = 6.283185307179586 * u(rng);
        g.dx[k] = dist * std::cos(phi);
        g.dy[k] = dist * std::sin(phi);
        g.vxi[k] = sym(rng), g.vyi[k] = sym(rng), g.vxj[k] = sym(rng), g.vyj[k] = sym(rng);
        g.wi[k] = 300.0 * sym(rng), g.wj[k] = 300.0 * sym(rng);
    }
    block_geometry(g, n, c.dt, false, bond, true);

    ContactStore& s = c.store;
    s.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        s.key[k] = pair_key(static_cast<std::uint32_t>(2 * k), static_cast<std::uint32_t>(2 * k + 1));
        s.kn[k] = 1e8 * (0.5 + u(rng));
        s.ks[k] = u(rng) < 0.1 ? 0.0 : s.kn[k] / 1.7;  // some without a shear spring
        s.cn[k] = 5.0 * u(rng);
        s.cs[k] = 5.0 * u(rng);
        const bool closed = g.gap[k] <= 0.0;
        // mostly the state of the last step (touching where closed), some about to switch
        s.touching[k] = (u(rng) < 0.85 ? closed : !closed) ? 1 : 0;
        s.fn[k] = s.touching[k] ? 1e8 * 1e-5 * u(rng) : 0.0;
        s.fs[k] = s.touching[k] ? 1e3 * sym(rng) : 0.0;  // some beyond fric * fn: slip
        s.fdn[k] = 10.0 * sym(rng);
        s.fds[k] = 10.0 * sym(rng);
        s.slipping[k] = u(rng) < 0.3 ? 1 : 0;
        s.carried[k] = u(rng) < 0.1 ? static_cast<float>(1e-9 * sym(rng)) : 0.0f;
        s.carry_age[k] = 0;
        const double b = u(rng);
        s.bond[k] = b < 0.5 ? BondState::bonded : b < 0.6 ? BondState::broken_tension : BondState::none;
        if (s.bond[k] != BondState::none) {
            // strengths around the stresses the random increments give: some bonds break
            s.pb_ten[k] = 1e6 * (0.2 + 50.0 * u(rng));
            s.pb_coh[k] = 1e6 * (0.2 + 50.0 * u(rng));
        }
        if (s.bond[k] == BondState::bonded) {
            s.pb_fn[k] = 10.0 * sym(rng);
            s.pb_fs[k] = 10.0 * sym(rng);
            s.pb_m[k] = 1e-3 * sym(rng);
        }
    }
    c.model = BlockModel{u(rng) < 0.2 ? 0.0 : 0.5, 0.577, u(rng) < 0.5 ? 1.0 : 0.6, dp_mode, lin_mode};
}

// The kernel's configuration of slot k, as World's advance_contact builds it.
ContactConfig config_of(const Case& c, std::size_t k) {
    const ContactStore& s = c.store;
    const GeometryBlock& g = c.geo;
    ContactConfig cfg;
    cfg.kn = s.kn[k], cfg.ks = s.ks[k], cfg.cn = s.cn[k], cfg.cs = s.cs[k];
    cfg.fric = c.model.fric;
    cfg.dp_mode = static_cast<std::uint8_t>(c.model.dp_mode);
    cfg.lin_mode = static_cast<std::uint8_t>(c.model.lin_mode);
    if (s.bond[k] == BondState::bonded) {
        cfg.pb_kn_area = g.pb_kn_area[k];
        cfg.pb_ks_area = g.pb_ks_area[k];
        cfg.pb_kn_inertia = g.pb_kn_inertia[k];
        cfg.pb_radius = g.pb_radius[k];
        cfg.pb_area = 2.0 * g.pb_radius[k];
        cfg.pb_inertia = g.pb_inertia[k];
        cfg.pb_ten = s.pb_ten[k];
        cfg.pb_coh = s.pb_coh[k];
        cfg.pb_tan_fa = c.model.pb_tan_fa;
        cfg.pb_mcf = c.model.pb_mcf;
    }
    return cfg;
}

ContactState state_of(const ContactStore& s, std::size_t k) {
    ContactState st = s.state(k);
    if (s.bond[k] != BondState::bonded) st.pb_fn = st.pb_fs = st.pb_m = 0.0;  // the kernel's view
    return st;
}

// Whether a slot of 0 .. n holds an intact bond (World::force_blocks' bonded_slots).
bool has_intact_bond(const Case& c, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k)
        if (c.store.bond[k] == BondState::bonded) return true;
    return false;
}

struct Tally {
    std::size_t steady = 0, scalar = 0, open = 0, slipping = 0, slip_booked = 0, broke = 0, switched = 0, mostly_open = 0;
};

bool open_slot(const Case& c, std::size_t k) {
    return c.geo.gap[k] > 0.0 && c.store.bond[k] != BondState::bonded && c.store.touching[k] == 0;
}

void expect_matches_kernel(const Case& before, const Case& after, const ForceBlock& f, std::size_t n, Tally& t) {
    const GeometryBlock& g = before.geo;
    std::size_t n_open = 0;
    for (std::size_t k = 0; k < n; ++k) n_open += open_slot(before, k) ? 1 : 0;
    const bool mostly_open = 2 * n_open > n;  // the whole block goes to the scalar path
    t.mostly_open += mostly_open ? 1 : 0;
    for (std::size_t k = 0; k < n; ++k) {
        const ContactStore& s0 = before.store;
        const ContactStore& s1 = after.store;
        const bool was = s0.touching[k] != 0, bonded = s0.bond[k] == BondState::bonded;
        if (mostly_open) {
            ASSERT_EQ(f.pass[k], ForceBlock::scalar) << k;
            ASSERT_TRUE(same_bits(s1.fn[k], s0.fn[k])) << k;
            continue;
        }
        if (open_slot(before, k)) {
            // World::force_blocks' skip: linear forces zeroed, nothing else, nothing dissipated
            ASSERT_EQ(f.pass[k], ForceBlock::open) << k;
            ++t.open;
            EXPECT_EQ(s1.fn[k], 0.0);
            EXPECT_EQ(s1.fs[k], 0.0);
            EXPECT_EQ(s1.fdn[k], 0.0);
            EXPECT_EQ(s1.fds[k], 0.0);
            EXPECT_EQ(s1.slipping[k], 0);
            EXPECT_EQ(f.de_dashpot[k], 0.0);
            EXPECT_EQ(f.de_slip[k], 0.0);
            continue;
        }
        ContactState st = state_of(s0, k);
        const ContactKinematics kin{g.gap[k], g.d_dn[k], g.d_ds[k], g.d_theta[k], before.dt};
        const ContactResultant r = update_contact(config_of(before, k), st, kin);
        const bool switched = st.touching != was;
        const bool regular = !switched && !r.broke && s0.carried[k] == 0.0f;
        t.broke += r.broke ? 1 : 0;
        t.switched += switched ? 1 : 0;
        if (!regular) {
            ASSERT_EQ(f.pass[k], ForceBlock::scalar) << k;
            ++t.scalar;
            // untouched, for the scalar kernel, which books its energy itself
            for (auto [a, b] : {std::pair{s1.fn[k], s0.fn[k]}, {s1.fs[k], s0.fs[k]}, {s1.fdn[k], s0.fdn[k]},
                                {s1.fds[k], s0.fds[k]}, {s1.pb_fn[k], s0.pb_fn[k]},
                                {s1.pb_fs[k], s0.pb_fs[k]}, {s1.pb_m[k], s0.pb_m[k]}})
                ASSERT_TRUE(same_bits(a, b)) << k;
            ASSERT_EQ(s1.slipping[k], s0.slipping[k]) << k;
            ASSERT_EQ(f.de_dashpot[k], 0.0) << k;
            ASSERT_EQ(f.de_slip[k], 0.0) << k;
            continue;
        }
        ASSERT_EQ(f.pass[k], ForceBlock::steady) << k;
        ++t.steady;
        t.slipping += st.slipping ? 1 : 0;
        for (auto [a, b, what] : {std::tuple{s1.fn[k], st.fn, "fn"}, {s1.fs[k], st.fs, "fs"}, {s1.fdn[k], st.fdn, "fdn"},
                                  {s1.fds[k], st.fds, "fds"}})
            ASSERT_TRUE(same_bits(a, b)) << what << " at " << k << ": " << a << " vs " << b;
        // the step's energies (the kernel's state started them at 0; equal as values: the kernel's
        // 0 + -0 is +0, and a sum does not tell them apart)
        ASSERT_EQ(f.de_dashpot[k], st.e_dashpot) << k;
        ASSERT_EQ(f.de_slip[k], st.e_slip) << k;
        t.slip_booked += f.de_slip[k] != 0.0 ? 1 : 0;
        ASSERT_EQ(s1.slipping[k] != 0, st.slipping) << k;
        if (bonded) {
            ASSERT_TRUE(same_bits(s1.pb_fn[k], st.pb_fn)) << k;
            ASSERT_TRUE(same_bits(s1.pb_fs[k], st.pb_fs)) << k;
            ASSERT_TRUE(same_bits(s1.pb_m[k], st.pb_m)) << k;
        } else {
            ASSERT_TRUE(same_bits(s1.pb_fn[k], s0.pb_fn[k])) << k;  // a broken bond's record stays
        }
        // the force and torques as World::force_blocks assembles them from the resultant
        const Vec2 nrm{g.nx[k], g.ny[k]};
        const Vec2 r1{g.r1x[k], g.r1y[k]};
        const Vec2 r2 = r1 - Vec2{g.dx[k], g.dy[k]};
        const Vec2 f2 = nrm * r.fn + nrm.perp() * r.fs;
        ASSERT_TRUE(same_bits(f.fx[k], f2.x)) << k;
        ASSERT_TRUE(same_bits(f.fy[k], f2.y)) << k;
        ASSERT_TRUE(same_bits(f.ti[k], -r1.cross(f2) - r.moment)) << k;
        ASSERT_TRUE(same_bits(f.tj[k], r2.cross(f2) + r.moment)) << k;
    }
}

// What a lean build of block_forces (a lane left out) must share with the full pass at slot k,
// bit for bit: the pass, the linear state and, for a steady slot, the force and torques.
void expect_same_slot(const Case& full, const ForceBlock& ff, const Case& lean, const ForceBlock& fl, std::size_t k,
                      std::size_t& steady) {
    ASSERT_EQ(ff.pass[k], fl.pass[k]) << k;
    for (auto [a, b] : {std::pair{full.store.fn[k], lean.store.fn[k]}, {full.store.fs[k], lean.store.fs[k]}})
        ASSERT_TRUE(same_bits(a, b)) << k;
    ASSERT_EQ(full.store.slipping[k], lean.store.slipping[k]) << k;
    ASSERT_EQ(ff.de_slip[k], fl.de_slip[k]) << k;
    if (ff.pass[k] != ForceBlock::steady) return;
    ++steady;
    for (auto [a, b] : {std::pair{ff.fx[k], fl.fx[k]}, {ff.fy[k], fl.fy[k]}, {ff.ti[k], fl.ti[k]}, {ff.tj[k], fl.tj[k]}})
        ASSERT_TRUE(same_bits(a, b)) << k;
}

}  // namespace

TEST(BlockForces, SteadySlotsAreTheKernelBitForBitAndTheRestAreLeftToIt) {
    std::mt19937_64 rng(21);
    Tally t;
    for (int round = 0; round < 400; ++round) {
        Case before;
        fill(before, rng, round % 2, (round / 2) % 4);
        Case after = before;
        ForceBlock f;
        // every length of the last, partial block, and the full one
        const std::size_t n = round % 3 ? GeometryBlock::capacity : 1 + static_cast<std::size_t>(round) % GeometryBlock::capacity;
        block_forces(after.geo, ContactArrays::of(after.store, 0), f, n, after.dt, after.model, has_intact_bond(after, n),
                     true);
        expect_matches_kernel(before, after, f, n, t);
        if (HasFatalFailure()) return;
        // the slots past n are not written
        for (std::size_t k = n; k < GeometryBlock::capacity; ++k) ASSERT_TRUE(same_bits(after.store.fn[k], before.store.fn[k]));
    }
    // every regime was exercised
    EXPECT_GT(t.steady, 10000u);
    EXPECT_GT(t.open, 1000u);
    EXPECT_GT(t.slipping, 1000u);
    EXPECT_GT(t.slip_booked, 1000u);
    EXPECT_GT(t.broke, 100u);
    EXPECT_GT(t.switched, 1000u);
    EXPECT_GT(t.scalar, t.broke + t.switched / 2);
    EXPECT_GT(t.mostly_open, 0u);  // a short last block happened to be mostly open
}

TEST(BlockForces, ContactArraysSeeTheStoreFromTheirFirstContact) {
    ContactStore s;
    s.resize(5);
    s.fn[3] = 7.0;
    s.slipping[3] = 1;
    const ContactArrays a = ContactArrays::of(s, 2);
    EXPECT_EQ(a.in.fn[1], 7.0);
    EXPECT_EQ(a.out.fn, a.in.fn);  // the same array, seen twice (block_forces.h)
    EXPECT_EQ(a.in.slipping[1], 1);
    EXPECT_EQ(a.kn, s.kn.data() + 2);
}

TEST(BlockForces, ABlockMostlyOfOpenSlotsIsLeftToTheScalarPath) {
    std::mt19937_64 rng(4);
    Case before;
    fill(before, rng, 0, 0);
    // 3 of every 4 slots unbonded, out of contact and staying out: open
    std::size_t open = 0;
    for (std::size_t k = 0; k < GeometryBlock::capacity; ++k) {
        if (k % 4 == 0) continue;
        before.store.bond[k] = BondState::none;
        before.store.touching[k] = 0;
        if (before.geo.gap[k] <= 0.0) before.geo.gap[k] = 1e-6;
        ++open;
    }
    ASSERT_GT(2 * open, GeometryBlock::capacity);
    Case after = before;
    ForceBlock f;
    block_forces(after.geo, ContactArrays::of(after.store, 0), f, GeometryBlock::capacity, after.dt, after.model,
                 has_intact_bond(after, GeometryBlock::capacity), true);
    for (std::size_t k = 0; k < GeometryBlock::capacity; ++k) {
        ASSERT_EQ(f.pass[k], ForceBlock::scalar) << k;
        ASSERT_TRUE(same_bits(after.store.fn[k], before.store.fn[k])) << k;
        ASSERT_EQ(after.store.slipping[k], before.store.slipping[k]) << k;
    }
}

TEST(BlockForces, ABlockWithoutIntactBondsGivesTheSameBitsWithoutTheBondPass) {
    // bonded_slots = false leaves the bond's lane out: every slot's state, pass and force must
    // be the ones of the full pass, and the bond records (a broken bond's) stay as they were.
    std::mt19937_64 rng(17);
    std::size_t steady = 0, broken = 0;
    for (int round = 0; round < 40; ++round) {
        Case before;
        fill(before, rng, round % 2, (round / 2) % 4);
        for (std::size_t k = 0; k < GeometryBlock::capacity; ++k) {
            if (before.store.bond[k] == BondState::bonded) before.store.bond[k] = BondState::broken_shear;
            broken += before.store.bond[k] != BondState::none ? 1 : 0;
        }
        Case full = before, lean = before;
        ForceBlock ff, fl;
        const std::size_t n = GeometryBlock::capacity;
        block_forces(full.geo, ContactArrays::of(full.store, 0), ff, n, full.dt, full.model, true, true);
        block_forces(lean.geo, ContactArrays::of(lean.store, 0), fl, n, lean.dt, lean.model, false, true);
        for (std::size_t k = 0; k < n; ++k) {
            ASSERT_NO_FATAL_FAILURE(expect_same_slot(full, ff, lean, fl, k, steady));
            for (auto [a, b] : {std::pair{full.store.fdn[k], lean.store.fdn[k]}, {full.store.fds[k], lean.store.fds[k]},
                                {lean.store.pb_fn[k], before.store.pb_fn[k]}, {lean.store.pb_fs[k], before.store.pb_fs[k]},
                                {lean.store.pb_m[k], before.store.pb_m[k]}})
                ASSERT_TRUE(same_bits(a, b)) << k;
            if (ff.pass[k] == ForceBlock::steady) {
                ASSERT_TRUE(same_bits(ff.de_dashpot[k], fl.de_dashpot[k])) << k;
            }
        }
    }
    EXPECT_GT(steady, 1000u);
    EXPECT_GT(broken, 1000u);
}

TEST(BlockForces, ABlockWithoutDashpotsGivesTheSameForcesWithoutTheDashpotPass) {
    // dashpots = false, for a block whose dashpot coefficients and forces are zero (a model with
    // beta_n = beta_s = 0): every slot's state, pass and force must be the full pass's, the
    // dashpot forces zero and no dashpot energy (the full pass books +-0).
    std::mt19937_64 rng(23);
    std::size_t steady = 0, bonded = 0;
    for (int round = 0; round < 40; ++round) {
        Case before;
        fill(before, rng, round % 2, (round / 2) % 4);
        for (std::size_t k = 0; k < GeometryBlock::capacity; ++k) {
            before.store.cn[k] = before.store.cs[k] = before.store.fdn[k] = before.store.fds[k] = 0.0;
            if (round % 3 == 0 && before.store.bond[k] == BondState::bonded) before.store.bond[k] = BondState::none;
            bonded += before.store.bond[k] == BondState::bonded ? 1 : 0;
        }
        Case full = before, lean = before;
        ForceBlock ff, fl;
        const std::size_t n = GeometryBlock::capacity;
        const bool bonds = has_intact_bond(before, n);
        block_forces(full.geo, ContactArrays::of(full.store, 0), ff, n, full.dt, full.model, bonds, true);
        block_forces(lean.geo, ContactArrays::of(lean.store, 0), fl, n, lean.dt, lean.model, bonds, false);
        for (std::size_t k = 0; k < n; ++k) {
            ASSERT_NO_FATAL_FAILURE(expect_same_slot(full, ff, lean, fl, k, steady));
            for (auto [a, b] : {std::pair{full.store.pb_fn[k], lean.store.pb_fn[k]}, {full.store.pb_fs[k], lean.store.pb_fs[k]},
                                {full.store.pb_m[k], lean.store.pb_m[k]}})
                ASSERT_TRUE(same_bits(a, b)) << k;
            if (ff.pass[k] == ForceBlock::steady) {
                ASSERT_EQ(ff.de_dashpot[k], 0.0) << k;
                ASSERT_EQ(fl.de_dashpot[k], 0.0) << k;
            }
            ASSERT_EQ(full.store.fdn[k], 0.0) << k;  // +-0 in the full pass
            ASSERT_EQ(full.store.fds[k], 0.0) << k;
            ASSERT_TRUE(same_bits(lean.store.fdn[k], 0.0)) << k;  // not written
            ASSERT_TRUE(same_bits(lean.store.fds[k], 0.0)) << k;
        }
    }
    EXPECT_GT(steady, 1000u);
    EXPECT_GT(bonded, 1000u);
}
