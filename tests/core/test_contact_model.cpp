// The force law alone, against closed forms (no World).
#include <gtest/gtest.h>

#include <cmath>

#include "core/engine/contact_model.h"

using namespace demcal;

TEST(ContactModel, DeformabilityStiffnessOfEqualDisksEqualsEmod) {
    ContactModelDef def;
    def.linear.emod = 55e9;
    def.linear.kratio = 2.0;
    const ContactConfig c = mix_ball_ball(def, 1e-3, 1e-3, 1.0, 1.0);
    EXPECT_DOUBLE_EQ(c.kn, 55e9);  // k_n = A E*/L = 2 r E / 2r, t = 1 m
    EXPECT_DOUBLE_EQ(c.ks, 27.5e9);
    // unequal disks: A = 2 min(R), L = R1 + R2
    const ContactConfig u = mix_ball_ball(def, 1e-3, 3e-3, 1.0, 1.0);
    EXPECT_DOUBLE_EQ(u.kn, 2e-3 * 55e9 / 4e-3);
}

TEST(ContactModel, DashpotCoefficientUsesContactMass) {
    ContactModelDef def;
    def.linear.emod = 1e8;
    def.linear.dp_nratio = 0.5;
    const ContactConfig c = mix_ball_ball(def, 0.01, 0.01, 2.0, 6.0);
    const double mc = 2.0 * 6.0 / 8.0;
    EXPECT_NEAR(c.cn, 2.0 * 0.5 * std::sqrt(mc * 1e8), 1e-9 * c.cn);
}

TEST(ContactModel, DampedTimestepFactorMatchesPhysicsTable) {
    // physics.md §7: 1.000, 0.905, 0.618, 0.414, 0.099 at beta 0, 0.1, 0.5, 1, 5
    EXPECT_NEAR(dashpot_timestep_factor(0.0), 1.000, 5e-4);
    EXPECT_NEAR(dashpot_timestep_factor(0.1), 0.905, 5e-4);
    EXPECT_NEAR(dashpot_timestep_factor(0.5), 0.618, 5e-4);
    EXPECT_NEAR(dashpot_timestep_factor(1.0), 0.414, 5e-4);
    EXPECT_NEAR(dashpot_timestep_factor(2.0), 0.236, 5e-4);
    EXPECT_NEAR(dashpot_timestep_factor(5.0), 0.099, 5e-4);
    EXPECT_NEAR(dashpot_timestep_factor(1.0), std::sqrt(2.0) - 1.0, 1e-15);
    EXPECT_NEAR(dashpot_timestep_factor(0.5), (std::sqrt(5.0) - 1.0) / 2.0, 1e-15);
    ContactModelDef def;
    def.linear.dp_nratio = 1.0;
    const ContactConfig c = mix_ball_ball(def, 1e-3, 1e-3, 1.0, 1.0);
    EXPECT_NEAR(c.dt_kn / c.kn, 1.0 / (0.41421356 * 0.41421356), 1e-5);
}

TEST(ContactModel, LinearPartCarriesNoTensionAndSlipsAtCoulombLimit) {
    ContactConfig c;
    c.kn = 100.0;
    c.ks = 50.0;
    c.fric = 0.5;
    ContactState s;
    ContactKinematics k{-0.01, 0.0, 0.0, 0.0, 1e-3};
    ContactResultant r = update_contact(c, s, k);
    EXPECT_DOUBLE_EQ(r.fn, 1.0);  // 100 N/m * 0.01 m
    k.d_ds = -0.004;              // shear trial 0.2 N < 0.5 N limit
    r = update_contact(c, s, k);
    EXPECT_DOUBLE_EQ(r.fs, 0.2);
    EXPECT_FALSE(s.slipping);
    k.d_ds = -0.01;  // trial 0.7 N > 0.5 N: slips, capped
    r = update_contact(c, s, k);
    EXPECT_DOUBLE_EQ(r.fs, 0.5);
    EXPECT_TRUE(s.slipping);
    // slip energy: work on the spring (0.5 (0.2 + 0.5) 0.01) minus stored change
    EXPECT_NEAR(s.e_slip, 0.5 * 0.7 * 0.01 - (0.25 - 0.04) / 100.0, 1e-15);
    k.gap = 0.001;  // open: no force at all
    r = update_contact(c, s, k);
    EXPECT_EQ(r.fn, 0.0);
    EXPECT_EQ(r.fs, 0.0);
}

TEST(ContactModel, BondIsStressFreeAtInstallationAndBreaksInTension) {
    BondDef b;
    b.pb_emod = 1e9;
    b.pb_ten = 1e6;
    b.pb_coh = 1e9;
    ContactConfig c;
    ContactState s;
    install_bond(b, 0.01, 0.01, b.pb_ten, b.pb_coh, c, s);
    EXPECT_EQ(s.bond, BondState::bonded);
    EXPECT_DOUBLE_EQ(c.pb_area, 0.02);  // 2 Rbar t
    EXPECT_NEAR(c.pb_inertia, 2.0 / 3.0 * 1e-6, 1e-18);
    EXPECT_NEAR(c.pb_kn_area, 1e9 / 0.02 * 0.02, 1e-6);
    EXPECT_EQ(s.pb_fn, 0.0);
    // pull: tension stress = kbar_n * stretch; breaks at stretch = ten / kbar_n = 2e-5 m
    ContactKinematics k{1e-6, -1.9e-5, 0.0, 0.0, 1e-6};
    ContactResultant r = update_contact(c, s, k);
    EXPECT_FALSE(r.broke);
    EXPECT_NEAR(bond_tensile_stress(c, s), 0.95e6, 1.0);
    k.d_dn = -0.2e-5;
    r = update_contact(c, s, k);
    EXPECT_TRUE(r.broke);
    EXPECT_EQ(s.bond, BondState::broken_tension);
    EXPECT_EQ(r.fn, 0.0);  // open gap, bond gone: nothing left
    EXPECT_GT(s.e_break, 0.0);
}

TEST(ContactModel, FirstClosingStepLoadsOnlyTheClosedPartOfTheStep) {
    // The gap goes from +3 mm to -2 mm in one step: the surfaces touched for 2/5 of it. In both
    // lin_modes the normal force is k_n times the 2 mm overlap (incremental mode scales the
    // step's increment by overlap / d_dn, PFC's activation correction), and the shear spring
    // takes 2/5 of the step's shear increment.
    for (int lin_mode : {0, 1}) {
        ContactConfig c;
        c.kn = 100.0;
        c.ks = 50.0;
        c.fric = 10.0;
        c.lin_mode = static_cast<std::uint8_t>(lin_mode);
        ContactState s;
        update_contact(c, s, ContactKinematics{0.003, -0.001, 0.0, 0.0, 1e-3});  // open
        const ContactResultant r = update_contact(c, s, ContactKinematics{-0.002, 0.005, -0.01, 0.0, 1e-3});
        EXPECT_DOUBLE_EQ(r.fn, 100.0 * 0.002) << "lin_mode " << lin_mode;
        EXPECT_DOUBLE_EQ(r.fs, 50.0 * 0.4 * 0.01) << "lin_mode " << lin_mode;
    }
}
