// Energy-exact stepping where contacts open and close (issue 10; README "Physics notes"): both
// lin_modes through the bilinear period, the ledger from step 0, and the timestep rule for
// contacts that can close. The long runs are in test_switching_slow.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include "tests/core/world_fixture.h"

using namespace demcal;
using namespace demcal::test;

namespace {

constexpr double r = 1e-3;         // [m]
constexpr double emod = 55e9;      // [Pa] the model defaults (E* = Ebar* = 55 GPa)
constexpr double density = 2500.0; // [kg/m^3]

double disk_mass() { return density * pi * r * r; }
// Equal disks: k_n = E* t and kbar_n Abar = (Ebar*/2r) (2r t) = Ebar* t [N/m].
double kn() { return emod; }
double kb() { return emod; }

}  // namespace

TEST(Switching, BothLinModesGiveTheBilinearPeriodAndConserveEnergy) {
    // A 1D bonded pair at the verge, released closing: compression with k_n + kb for half a
    // period, tension with kb alone for the other half. Closed form T = pi/w_c + pi/w_t with
    // w = sqrt(k/m_c); the central difference shortens each half by its own dispersion,
    // w_h = (2/dt) asin(w dt / 2), which the check allows for exactly.
    const double mc = 0.5 * disk_mass();
    std::vector<double> periods;
    for (int lin_mode : {0, 1}) {
        CustomDef d = free_bonded_pair(r, 0.0);
        d.model.linear.lin_mode = lin_mode;
        for (auto& disk : d.disks) disk.fixed = dof_y | dof_rot;
        d.disks[0].vx = 1e-3;
        d.disks[1].vx = -1e-3;
        World w = build_world(d);
        const double dt = w.timestep();
        RunContext ctx;
        const double e0 = total_energy(w);
        auto gap = [&] { return w.bodies().x[1] - w.bodies().x[0] - 2.0 * r; };
        double g_prev = gap(), t_prev = 0.0, worst = 0.0;
        std::vector<double> closings;  // times the gap crosses zero, closing
        for (int k = 0; k < 20000; ++k) {
            w.step(ctx);
            const double g = gap();
            if (g_prev > 0.0 && g <= 0.0) closings.push_back(t_prev + (w.time() - t_prev) * g_prev / (g_prev - g));
            g_prev = g;
            t_prev = w.time();
            worst = std::max(worst, std::abs(total_energy(w) / e0 - 1.0));
        }
        ASSERT_GT(closings.size(), 100u);
        const double period = (closings.back() - closings.front()) / static_cast<double>(closings.size() - 1);
        auto half = [&](double k) { return pi / ((2.0 / dt) * std::asin(std::sqrt(k / mc) * dt / 2.0)); };
        const double discrete = half(kn() + kb()) + half(kb());
        const double exact = pi / std::sqrt((kn() + kb()) / mc) + pi / std::sqrt(kb() / mc);
        SCOPED_TRACE("lin_mode " + std::to_string(lin_mode));
        EXPECT_NEAR(period, discrete, 1e-3 * exact);
        EXPECT_NEAR(period, exact, 0.03 * exact);  // dt is about T / 10 here
        EXPECT_LT(worst, 1e-6);
        std::cout << "[ report ] lin_mode " << lin_mode << ": period / closed form - 1 = " << period / exact - 1.0
                  << " (discrete " << discrete / exact - 1.0 << "), max |E/E0 - 1| " << worst << "\n";
        periods.push_back(period);
    }
    EXPECT_NEAR(periods[0], periods[1], 1e-9 * periods[0]);
}

TEST(Switching, LedgerOfAnUndampedRunIsFlatFromStepZero) {
    // A bonded lattice released from overlaps of 1e-4 r, frictionless and undamped: the ledger
    // total must not move from step 0 on (the synchronised 1/2 m |v^n|^2 swings by ~2 % here).
    // (With friction, stick-slip switching leaves a defect of its own, about 1e-4 at the
    // default timestep, which switch_corrections() does not cancel.)
    CustomDef d = bonded_lattice(12, 12, r, 1e-4, 1e-3, 11);
    d.model.linear.fric = 0.0;
    World w = build_world(d);
    const double worst = max_energy_deviation(w, 3000);
    std::cout << "[ report ] max |E/E0 - 1| from step 0: " << worst << "\n";
    EXPECT_LT(worst, 1e-5);
}

TEST(Switching, AutomaticTimestepCountsAnOpenContactWithItsClosedStiffness) {
    // A free bonded pair with a gap inside the Verlet margin: its linear spring is open now, but
    // the timestep must hold for bond + linear once it closes, in every mode of the pair
    // (normal: (k_n + kb) / m_c; shear with same-sense rotation: (k_s + kb_s)(2/m + 2 a^2/I);
    // bending: 2 kb I / I_disk), with the damped factor of the normal dashpot.
    for (double beta : {0.0, 1.0}) {
        CustomDef d = free_bonded_pair(r, 0.05 * r);
        d.model.linear.dp_nratio = beta;
        d.bond_pairs.clear();
        d.bonds = BondMode::touching;
        d.bond_gap = 0.1 * r;
        World w = build_world(d);
        ASSERT_EQ(w.bond_counts().intact, 1u);
        const double m = disk_mass(), inertia = 0.5 * m * r * r, mc = 0.5 * m, a = 1.025 * r;
        const double w_normal = std::sqrt((kn() + kb()) / mc);
        const double zeta = beta * std::sqrt(kn() / (kn() + kb()));  // c = 2 beta sqrt(m_c k_n)
        const double w_shear = std::sqrt((kn() + kb()) * (2.0 / m + 2.0 * a * a / inertia));
        const double w_bend = std::sqrt(2.0 * kb() * (2.0 / 3.0) * r * r / inertia);
        const double exact = std::min({2.0 / w_normal * dashpot_timestep_factor(zeta), 2.0 / w_shear, 2.0 / w_bend});
        SCOPED_TRACE("beta " + std::to_string(beta));
        EXPECT_LE(w.timestep(), 0.8 * exact);
        // and the pair, released closing, runs through many closings without blowing up
        w.bodies().vx[0] = 1e-2;
        w.bodies().vx[1] = -1e-2;
        RunContext ctx;
        ASSERT_NO_THROW(w.run(20000, ctx));
    }
}

TEST(Switching, ADefectNotCancelledWithinSixteenStepsIsGivenUp) {
    // Two fixed, overlapping disks: their contact is closed and at rest, so a carried switching
    // defect can never be cancelled (the correction force needs relative motion along n). It is
    // retried for World::max_carry_steps corrections after the switch and then given up, not
    // carried (and re-recorded) for the rest of the run; the ledger is untouched by it.
    CustomDef d = disk_pair(r, -1e-3 * r);
    for (auto& disk : d.disks) disk.fixed = dof_all;
    World w = build_world(d);
    ASSERT_EQ(w.contacts().size(), 1u);
    PairList contacts = w.contact_list();
    const float defect = 3.0e-9f;  // [J]
    contacts.state[0].carried = defect;
    contacts.state[0].carry_age = 0;
    w.restore_contacts(contacts);
    const double balance0 = total_energy(w);
    RunContext ctx;
    int recorded = 0;
    for (int k = 0; k < 3 * World::max_carry_steps; ++k) {
        w.step(ctx);
        if (w.switched_last_step() == 1) ++recorded;
        if (k == 7) {
            // the age travels with the exchange form (a saved specimen resumes the count)
            EXPECT_EQ(w.contacts().state(0).carry_age, 8);
            EXPECT_EQ(w.contacts().state(0).carried, defect);
        }
    }
    EXPECT_EQ(recorded, World::max_carry_steps);
    EXPECT_EQ(w.switch_defects_given_up(), 1u);
    EXPECT_EQ(w.switch_energy_given_up(), static_cast<double>(defect));  // exactly: e was 0
    EXPECT_EQ(w.contacts().state(0).carried, 0.0f);
    EXPECT_EQ(total_energy(w), balance0);
}
