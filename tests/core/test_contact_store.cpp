// The compact contact store (core/engine/contact_store.h): a bond's geometry and the timestep
// stiffness are derived from the radii and the model, not stored, and must be the values mixing
// and install_bond produce, bit for bit; a saved bond that does not fit its disks is refused.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <tuple>

#include "core/engine/world.h"
#include "core/error.h"

using namespace demcal;

namespace {

constexpr double r1 = 1.0e-3, r2 = 1.37e-3, rho = 2650.0;  // [m], [kg/m^3]

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

WorldSettings bonded_settings() {
    WorldSettings s;
    s.model.kind = ContactModelKind::linearpbond;
    s.model.linear.dp_nratio = 0.3;
    s.model.linear.dp_sratio = 0.2;
    s.model.linear.kratio = 1.7;
    s.model.bond.pb_rmul = 0.8;
    s.model.bond.pb_kratio = 2.3;
    s.model.bond.pb_ten = 1e6;  // weak, so that a pull breaks it
    s.timestep = 1e-8;
    return s;
}

// Two touching disks of different radii, bonded, the first one held.
World bonded_pair(double radius2 = r2) {
    World w(bonded_settings());
    w.bodies().add(0.0, 0.0, r1, rho);
    w.bodies().add(r1 + radius2, 0.0, radius2, rho);
    w.bodies().fixed[0] = dof_all;
    w.refresh();
    EXPECT_TRUE(w.install_bond(0, 1, 7));
    return w;
}

}  // namespace

TEST(ContactStore, DerivedBondConfigurationIsTheMixedOneBitForBit) {
    World w = bonded_pair();
    ASSERT_EQ(w.contacts().size(), 1u);
    const ContactConfig got = w.contact_config(0);
    const WorldSettings s = bonded_settings();
    const double m2 = rho * 3.14159265358979323846 * r2 * r2;
    ContactConfig want = mix_ball_ball(s.model, r1, r2, std::numeric_limits<double>::infinity(), m2);
    ContactState st;
    install_bond(s.model.bond, r1, r2, got.pb_ten, got.pb_coh, want, st);
    for (auto [a, b, what] : {std::tuple{got.kn, want.kn, "kn"}, {got.ks, want.ks, "ks"}, {got.cn, want.cn, "cn"},
                              {got.cs, want.cs, "cs"}, {got.dt_kn, want.dt_kn, "dt_kn"}, {got.dt_ks, want.dt_ks, "dt_ks"},
                              {got.pb_kn_area, want.pb_kn_area, "pb_kn_area"}, {got.pb_ks_area, want.pb_ks_area, "pb_ks_area"},
                              {got.pb_kn_inertia, want.pb_kn_inertia, "pb_kn_inertia"}, {got.pb_radius, want.pb_radius, "pb_radius"},
                              {got.pb_area, want.pb_area, "pb_area"}, {got.pb_inertia, want.pb_inertia, "pb_inertia"},
                              {got.pb_tan_fa, want.pb_tan_fa, "pb_tan_fa"}})
        EXPECT_TRUE(same_bits(a, b)) << what << ": " << a << " vs " << b;
    EXPECT_GT(got.pb_kn_area, 0.0);
    EXPECT_EQ(w.contacts().state(0).bond, BondState::bonded);
}

TEST(ContactStore, BrokenBondKeepsItsStrengthBooksItsEnergyOnceAndStiffensNothing) {
    World w = bonded_pair();
    const ContactConfig intact = w.contact_config(0);
    const double dt_intact = w.critical_timestep();
    w.bodies().vx[1] = 2.0;  // [m/s] pull the free disk away: the weak bond breaks in tension
    RunContext ctx;
    for (int k = 0; k < 20000 && w.contacts().state(0).bond == BondState::bonded; ++k) w.step(ctx);
    ASSERT_EQ(w.contacts().size(), 1u) << "the broken contact is still listed (within the margin)";
    const ContactState st = w.contacts().state(0);
    ASSERT_EQ(st.bond, BondState::broken_tension);
    const ContactConfig broken = w.contact_config(0);
    EXPECT_EQ(broken.pb_kn_area, 0.0);
    EXPECT_EQ(broken.pb_radius, 0.0);
    EXPECT_EQ(broken.pb_ten, intact.pb_ten) << "the strengths stay with the broken bond";
    // the timestep stiffness is the linear spring's alone, as mixing computes it
    EXPECT_TRUE(same_bits(broken.dt_kn, dashpot_inflated(intact.kn, 0.3)));
    EXPECT_TRUE(same_bits(broken.dt_ks, dashpot_inflated(intact.ks, 0.2)));
    EXPECT_GT(w.critical_timestep(), dt_intact) << "the bond's stiffness left the estimate";
    // the released strain energy is in the store's total (not per contact), booked once
    EXPECT_EQ(st.e_break, 0.0);
    const double released = w.energy().bond_break;
    EXPECT_GT(released, 0.0);
    EXPECT_EQ(released, w.contacts().dissipated.bond_break.value());
    for (int k = 0; k < 100; ++k) w.step(ctx);
    EXPECT_EQ(w.energy().bond_break, released);
}

TEST(ContactStore, DashpotFreeOnceAModelWithoutDashpotsHasWrittenZeroDashpotForces) {
    // dashpot_free() lets the force stage leave the dashpots out (block_forces): it must be false
    // while a coefficient or a stored force is non-zero, and true after the first stage of a
    // model without dashpots, which from then on dissipates nothing in them.
    World w = bonded_pair();
    w.bodies().vx[1] = 0.05;  // [m/s] a slow pull: the dashpots act, the bond holds
    RunContext ctx;
    for (int k = 0; k < 100; ++k) w.step(ctx);
    EXPECT_FALSE(w.contacts().dashpot_free());
    ASSERT_NE(w.contacts().fdn[0], 0.0);
    ContactModelDef m = w.settings().model;
    m.linear.dp_nratio = m.linear.dp_sratio = 0.0;
    w.set_model(m);
    EXPECT_EQ(w.contacts().cn[0], 0.0);
    EXPECT_FALSE(w.contacts().dashpot_free()) << "the stored dashpot force is last step's";
    w.step(ctx);
    EXPECT_TRUE(w.contacts().dashpot_free());
    EXPECT_EQ(w.contacts().fdn[0], 0.0);
    EXPECT_EQ(w.contacts().fds[0], 0.0);
    const double e_dashpot = w.energy().dashpot;
    for (int k = 0; k < 100; ++k) w.step(ctx);
    EXPECT_TRUE(same_bits(w.energy().dashpot, e_dashpot));
    EXPECT_EQ(w.contacts().state(0).bond, BondState::bonded);
    m.linear.dp_nratio = 0.3;
    w.set_model(m);
    EXPECT_FALSE(w.contacts().dashpot_free());
    // back to none before any step: the stored forces are zero already, and the first stage's
    // rescan finds the store free again
    m.linear.dp_nratio = 0.0;
    w.set_model(m);
    w.step(ctx);
    EXPECT_TRUE(w.contacts().dashpot_free());
}

TEST(ContactStore, RestoreKeepsABondThatFitsItsDisksAndRefusesOneThatDoesNot) {
    World a = bonded_pair();
    RunContext ctx;
    a.bodies().vx[1] = 0.01;
    a.run(50, ctx);  // some bond force to carry over
    const PairList saved = a.contact_list();

    World same(bonded_settings());
    same.bodies() = a.bodies();
    same.refresh();
    same.restore_contacts(saved);
    const PairList back = same.contact_list();
    ASSERT_EQ(back.size(), saved.size());
    EXPECT_EQ(std::memcmp(&back.config[0], &saved.config[0], sizeof(ContactConfig)), 0);
    EXPECT_EQ(back.state[0].pb_fn, saved.state[0].pb_fn);
    EXPECT_NE(saved.state[0].pb_fn, 0.0);

    World grown(bonded_settings());
    grown.bodies() = a.bodies();
    grown.bodies().set_radius(1, 1.01 * r2);  // radii changed after bonding
    grown.refresh();
    EXPECT_THROW(grown.restore_contacts(saved), InputError);
}
