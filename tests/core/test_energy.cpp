// Energy conservation and the ledger (physics.md §1.4, §2; issue: verification tests 3 and 4).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numeric>
#include <vector>

#include "tests/core/world_fixture.h"

using namespace demcal;
using namespace demcal::test;

namespace {

constexpr double r = 1e-3;


double stddev(const std::vector<double>& v) {
    const double m = mean(v, 0, v.size());
    double s = 0.0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / static_cast<double>(v.size()));
}

}  // namespace

TEST(Energy, FluctuationFallsAsTimestepSquared) {
    CustomDef d = bonded_lattice(12, 12, r, 1e-4, 1e-3, 11);
    World probe = build_world(d);
    const double dt = probe.timestep();
    const double span = 4000 * dt;  // same simulated time for both
    auto fluctuation = [&](double step) {
        CustomDef dd = d;
        dd.timestep = step;
        World w = build_world(dd);
        const int n = static_cast<int>(std::lround(span / step));
        return stddev(energy_series(w, n, 1));
    };
    const double f1 = fluctuation(dt), f2 = fluctuation(0.5 * dt);
    const double ratio = f1 / f2;  // 4 for a second-order integrator
    EXPECT_GT(ratio, 3.0) << f1 << " vs " << f2;
    EXPECT_LT(ratio, 5.5) << f1 << " vs " << f2;
}

TEST(Energy, DampedLedgerClosesAndResidualShrinksWithTimestep) {
    // Dashpots in normal and shear take the initial kinetic energy; the ledger must account for
    // it: |stored + dissipated - work - initial| <= 0.1 % of the input energy.
    CustomDef d = bonded_lattice(12, 12, r, 1e-4, 1e-2, 3);
    d.model.linear.dp_nratio = 0.3;
    d.model.linear.dp_sratio = 0.3;
    World probe = build_world(d);
    const double dt = probe.timestep();
    // the lattice starts overlapped: its initial strain energy is released and damped
    const double input = probe.energy().stored();
    auto residual = [&](double step) {
        CustomDef dd = d;
        dd.timestep = step;
        World w = build_world(dd);
        const double e0 = total_energy(w);
        RunContext ctx;
        w.run(static_cast<std::uint64_t>(std::lround(3000 * dt / step)), ctx);
        EXPECT_GT(w.energy().dashpot, 0.1 * input);  // the dashpots did work
        return std::abs(total_energy(w) - e0);
    };
    const double r1 = residual(dt), r2 = residual(0.5 * dt);
    EXPECT_LT(r1, 1e-3 * input);
    EXPECT_LT(r2, r1);
}

TEST(Energy, WallWorkIsBooked) {
    // A wall pushing a disk: the work the wall does equals the energy the disk ends up with.
    CustomDef d = disk_pair(0.01, 0.001);
    d.disks.pop_back();
    d.model.linear.emod = 1e8;
    WallDef wall;
    wall.p0 = {0.0115, -0.05};
    wall.p1 = {0.0115, 0.05};
    wall.velocity = {-0.5, 0.0};
    wall.material.emod = 1e8;
    d.walls = {wall};
    auto mismatch = [&](double dt_scale) {
        CustomDef dd = d;
        dd.timestep = dt_scale * build_world(d).timestep();
        World w = build_world(dd);
        RunContext ctx;
        w.run(static_cast<std::uint64_t>(3000 / dt_scale), ctx);
        const EnergyLedger e = w.energy();
        EXPECT_GT(e.boundary_work, 0.0);
        return std::abs(e.stored() - e.boundary_work) / e.boundary_work;
    };
    const double coarse = mismatch(1.0), fine = mismatch(0.1);
    EXPECT_LT(fine, 2e-3);
    EXPECT_LT(fine, coarse);
}

namespace {

// The ledger's strain terms as the kernel's functions give them from each contact's
// configuration and state (World::energy computes the ball-ball ones from the store's arrays).
EnergyLedger contact_terms_by_kernel(const World& w) {
    EnergyLedger e;
    for (std::size_t c = 0; c < w.contacts().size(); ++c) e.add_contact(w.contact_config(c), w.contacts().state(c));
    for (std::size_t c = 0; c < w.wall_contacts().size(); ++c)
        e.add_contact(w.wall_contacts().config[c], w.wall_contacts().state[c]);
    return e;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A vibrating bonded lattice with dashpots (every contact closed and bonded: no switching
// defect pending, so the linear strain term is the contacts' alone).
CustomDef vibrating_lattice() {
    CustomDef d = bonded_lattice(12, 12, r, 1e-3, 0.05, 5);
    d.model.linear.dp_nratio = 0.1;
    d.model.linear.dp_sratio = 0.05;
    d.model.linear.fric = 0.3;
    d.model.linear.kratio = 1.5;  // k_s != k_n and the bond's too: each term of its own
    d.model.bond.pb_kratio = 2.0;
    return d;
}

}  // namespace

TEST(Energy, ContactTermsFromTheArraysAreTheKernelsBitForBit) {
    World w = build_world(vibrating_lattice());
    RunContext ctx;
    w.run(300, ctx);
    const EnergyLedger got = w.energy(), want = contact_terms_by_kernel(w);
    EXPECT_GT(want.strain_bond, 0.0);
    EXPECT_GT(want.strain_linear, 0.0);
    EXPECT_TRUE(same_bits(got.strain_linear, want.strain_linear)) << got.strain_linear << " vs " << want.strain_linear;
    EXPECT_TRUE(same_bits(got.strain_bond, want.strain_bond)) << got.strain_bond << " vs " << want.strain_bond;
    // the store keeps the dissipated energies as totals only (contact_store.h)
    EXPECT_EQ(want.dashpot, 0.0);
    EXPECT_GT(got.dashpot, 0.0);
}

TEST(Energy, DashpotTotalIsTheTrapezoidWorkOfEveryContactAtEveryStep) {
    // The store books the dashpots' energy per block and step (World::join_force_stage). An
    // independent reference from the stored forces alone: a bonded contact's dashpot force is
    // f_dn = c_n d_dn / dt, so d_dn = f_dn dt / c_n, and its step's energy is the trapezoid
    // 1/2 (f_old + f_new) d over both components (physics.md §1.2). Summed over every contact and
    // step it must match the total to round-off (a relative 1e-12; a block booked twice or not at
    // all moves it by its share: this lattice's ~400 contacts are 4 blocks).
    World w = build_world(vibrating_lattice());
    RunContext ctx;
    w.run(50, ctx);
    const ContactStore& s = w.contacts();
    const std::vector<std::uint64_t> keys = s.key;
    const double e0 = w.energy().dashpot;
    const double dt = w.timestep();
    double reference = 0.0;
    for (int step = 0; step < 300; ++step) {
        const std::vector<double> fdn0 = s.fdn, fds0 = s.fds;
        w.step(ctx);
        ASSERT_EQ(s.key, keys) << "the contact list must stay as it is for the reference";
        for (std::size_t c = 0; c < s.size(); ++c) {
            ASSERT_EQ(s.bond[c], BondState::bonded);
            const double d_dn = s.fdn[c] * dt / s.cn[c], d_ds = -s.fds[c] * dt / s.cs[c];
            reference += 0.5 * ((fdn0[c] + s.fdn[c]) * d_dn - (fds0[c] + s.fds[c]) * d_ds);
        }
    }
    const double booked = w.energy().dashpot - e0;
    EXPECT_GT(reference, 0.0);
    EXPECT_NEAR(booked, reference, 1e-12 * reference);
}

TEST(Energy, BrokenBondTermsFromTheArraysAreTheKernels) {
    // Bonds near their strength (the lattice's overlap loads them in tension): broken bonds (their
    // released energy, no strain) beside intact ones (about 110 and 150 of 261 here).
    CustomDef d = bonded_lattice(10, 10, r, 1e-3, 0.5, 9);
    d.model.bond.pb_ten = d.model.bond.pb_coh = 5.5e7;
    d.model.linear.dp_nratio = 0.05;
    World w = build_world(d);
    const double input = w.energy().stored();
    const double balance0 = w.energy().balance();
    RunContext ctx;
    w.run(400, ctx);
    std::size_t broken = 0, intact = 0;
    for (std::size_t c = 0; c < w.contacts().size(); ++c) {
        broken += w.contacts().bond[c] == BondState::broken_tension || w.contacts().bond[c] == BondState::broken_shear;
        intact += w.contacts().bond[c] == BondState::bonded;
    }
    ASSERT_GT(broken, 0u);
    ASSERT_GT(intact, 0u);
    const EnergyLedger got = w.energy(), want = contact_terms_by_kernel(w);
    EXPECT_TRUE(same_bits(got.strain_bond, want.strain_bond)) << got.strain_bond << " vs " << want.strain_bond;
    // The released energy is in the store's total (a third of the input here), and it closes the
    // ledger: what is left is the switching defect of contacts opening from half a radius of
    // overlap (1.5 % of the input, 5 % of the released energy); without the released energy, or
    // with it booked twice, the residual would be the whole of it.
    EXPECT_EQ(want.bond_break, 0.0);
    EXPECT_GT(got.bond_break, 0.2 * input);
    EXPECT_LT(std::abs(got.balance() - balance0), 0.1 * got.bond_break);
}
