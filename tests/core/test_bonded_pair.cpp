// A bonded pair under prescribed motion (physics.md §1.3): tension, shear and bending against
// kbar_n Abar, kbar_s Abar, kbar_n Ibar and the breakage criteria.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/core/world_fixture.h"

using namespace demcal;
using namespace demcal::test;

namespace {

constexpr double r = 0.01;  // [m]

CustomDef bonded_pair() {
    CustomDef d = disk_pair(r, 0.0);
    d.model.kind = ContactModelKind::linearpbond;
    d.model.bond.pb_emod = 55e9;
    d.model.bond.pb_kratio = 1.0;
    d.model.bond.pb_ten = 70e6;
    d.model.bond.pb_coh = 150e6;
    d.model.bond.pb_fa = 30.0;
    d.bonds = BondMode::pairs;
    d.bond_pairs = {{0, 1}};
    d.disks[0].fixed = dof_all;
    d.disks[1].fixed = dof_all;
    return d;
}

double kbar_n() { return 55e9 / (2.0 * r); }  // [Pa/m]
double area() { return 2.0 * r; }             // [m^2], t = 1 m

}  // namespace

TEST(BondedPair, TensionForceIsLinearAndBreaksAtTensileStrength) {
    CustomDef d = bonded_pair();
    const double s_break = 70e6 / kbar_n();  // stretch at which sigma = pb_ten
    d.disks[1].vx = s_break / 2000.0 / 1e-7; // reach it in ~2000 steps of 1e-7 s
    d.timestep = 1e-7;
    World w = build_world(d);
    RunContext ctx;
    double stretch_at_break = -1.0;
    for (int k = 0; k < 4000 && stretch_at_break < 0.0; ++k) {
        w.step(ctx);
        const double stretch = w.bodies().x[1] - w.bodies().x[0] - 2.0 * r;
        const ContactState& st = w.contacts().state(0);
        if (st.bond == BondState::bonded && k % 100 == 50) {
            // force = kbar_n Abar * stretch (tension: pb_fn negative)
            EXPECT_NEAR(-st.pb_fn, kbar_n() * area() * stretch, 1e-9 * kbar_n() * area() * s_break);
        }
        if (st.bond == BondState::broken_tension) stretch_at_break = stretch;
    }
    ASSERT_GT(stretch_at_break, 0.0);
    EXPECT_NEAR(stretch_at_break, s_break, 0.005 * s_break);
    EXPECT_EQ(w.bond_counts().broken_tension, 1u);
}

TEST(BondedPair, ShearBreaksAtCohesionMinusTensionTimesTanPhi) {
    // Move disk 2 along a direction with both opening and shear; rotations are fixed so the bond
    // carries no moment. Shear strength falls with tension: tau_c = c - sigma tan(phi).
    const double theta = 80.0 * pi / 180.0;  // mostly shear
    CustomDef d = bonded_pair();
    d.model.bond.pb_ten = 1e12;  // tension never governs here
    const double tan_phi = std::tan(30.0 * pi / 180.0);
    const double kbar_s = kbar_n();  // pb_kratio = 1
    // sigma = kbar_n s cos(theta), tau = kbar_s s sin(theta): tau = c - sigma tan(phi)
    const double s_break = 150e6 / (kbar_s * std::sin(theta) + kbar_n() * std::cos(theta) * tan_phi);
    const double dt = 1e-7, v = s_break / 2000.0 / dt;
    d.disks[1].vx = v * std::cos(theta);
    d.disks[1].vy = v * std::sin(theta);
    d.timestep = dt;
    World w = build_world(d);
    RunContext ctx;
    double s_at_break = -1.0;
    for (int k = 0; k < 4000 && s_at_break < 0.0; ++k) {
        w.step(ctx);
        if (w.contacts().state(0).bond == BondState::broken_shear) s_at_break = v * w.time();
    }
    ASSERT_GT(s_at_break, 0.0);
    EXPECT_NEAR(s_at_break, s_break, 0.005 * s_break);
}

TEST(BondedPair, BendingMomentIsKbarNTimesIbarTimesRotation) {
    CustomDef d = bonded_pair();
    d.model.bond.pb_ten = 1e12;
    d.model.bond.pb_coh = 1e12;
    d.disks[1].spin = 1.0;  // [rad/s], prescribed (rotation fixed)
    d.timestep = 1e-7;
    World w = build_world(d);
    RunContext ctx;
    w.run(1000, ctx);
    const double dtheta = 1.0 * w.time();
    const double inertia = 2.0 / 3.0 * r * r * r;
    EXPECT_NEAR(-w.contacts().state(0).pb_m, kbar_n() * inertia * dtheta, 1e-9 * kbar_n() * inertia * dtheta);
}

TEST(BondedPair, BrokenBondLeavesOnlyTheNoTensionFrictionalContact) {
    CustomDef d = bonded_pair();
    const double s_break = 70e6 / kbar_n();
    d.disks[1].vx = s_break / 200.0 / 1e-7;
    d.timestep = 1e-7;
    World w = build_world(d);
    RunContext ctx;
    w.run(400, ctx);
    ASSERT_EQ(w.bond_counts().broken_tension, 1u);
    // apart and unbonded: no force on either disk
    EXPECT_EQ(w.bodies().fx[0], 0.0);
    EXPECT_EQ(w.bodies().fx[1], 0.0);
}
