// ParticleSnapshot: a faithful copy of a world at one instant (disks, loads, bonds and their
// states), displacements as minimum images across a periodic side, and snapshots at chosen times.

#include <gtest/gtest.h>

#include <cmath>

#include "core/engine/snapshot.h"
#include "tests/core/world_fixture.h"

namespace demcal {
namespace {

TEST(Snapshot, CopiesDisksLoadsAndBondsOfAWorld) {
    World w = build_world(test::bonded_lattice(6, 5, 0.01, 0.01, 0.0, 3));
    const std::vector<double> x0 = w.bodies().x, y0 = w.bodies().y;
    w.bodies().vx[0] = 0.5;  // something moves
    RunContext ctx;
    w.run(50, ctx);
    const ParticleSnapshot s = take_snapshot(w, "end", x0, y0);
    ASSERT_EQ(s.disks(), w.bodies().size());
    EXPECT_EQ(s.label, "end");
    EXPECT_DOUBLE_EQ(s.time_s, w.time());
    double load = 0.0, expected = 0.0;
    for (std::uint32_t i = 0; i < s.disks(); ++i) {
        EXPECT_DOUBLE_EQ(s.dx[i], w.bodies().x[i] - x0[i]);
        EXPECT_DOUBLE_EQ(s.dy[i], w.bodies().y[i] - y0[i]);
        EXPECT_DOUBLE_EQ(s.vx[i], w.synced_velocity(i).x);
        EXPECT_DOUBLE_EQ(s.radius[i], w.bodies().radius[i]);
        load += s.contact_force[i];
    }
    for (std::size_t k = 0; k < w.contacts().size(); ++k) {
        const ContactState st = w.contacts().state(k);
        expected += 2.0 * std::hypot(st.fn + st.fdn + st.pb_fn, st.fs + st.fds + st.pb_fs);  // both ends
    }
    EXPECT_GT(expected, 0.0);
    EXPECT_NEAR(load, expected, 1e-12 * expected);
    const BondCounts a = s.bond_counts(), b = w.bond_counts();
    EXPECT_GT(a.intact, 0u);
    EXPECT_EQ(a.intact, b.intact);
    EXPECT_EQ(s.bonds(), b.intact + b.broken_tension + b.broken_shear);
    for (std::size_t k = 0; k < s.bonds(); ++k) EXPECT_LT(s.bond_i[k], s.bond_j[k]);
}

TEST(Snapshot, BrokenBondsKeepTheirMode) {
    CustomDef d = test::bonded_lattice(6, 5, 0.01, 0.01, 0.0, 3);
    d.model.bond.pb_ten = 1e5;  // weak: a fast disk tears its bonds
    d.model.bond.pb_coh = 1e5;
    World w = build_world(d);
    w.bodies().vx[0] = -2.0;
    w.bodies().vy[0] = -2.0;
    RunContext ctx;
    w.run(20, ctx);
    const BondCounts b = w.bond_counts();
    ASSERT_GT(b.broken_tension + b.broken_shear, 0u);
    const BondCounts a = take_snapshot(w, "x").bond_counts();
    EXPECT_EQ(a.intact, b.intact);
    EXPECT_EQ(a.broken_tension, b.broken_tension);
    EXPECT_EQ(a.broken_shear, b.broken_shear);
}

TEST(Snapshot, PeriodicDisplacementIsTheMinimumImage) {
    Bodies b;
    b.add(0.099, 0.0, 0.001, 2500.0);
    const std::vector<double> x_ref{0.001}, y_ref{0.0};  // it crossed the side at x = 0 / 0.1
    ParticleSnapshot s;
    fill_snapshot(b, PairList{}, x_ref, y_ref, 0.1, s);
    EXPECT_NEAR(s.dx[0], -0.002, 1e-15);
    fill_snapshot(b, PairList{}, x_ref, y_ref, 0.0, s);
    EXPECT_NEAR(s.dx[0], 0.098, 1e-15);
}

TEST(Snapshot, ScheduleTakesEachTimeOnceInOrder) {
    World w = build_world(test::bonded_lattice(4, 4, 0.01, 0.01, 0.01, 5));
    RunContext ctx;
    w.run(10, ctx);
    const double t0 = w.time(), dt = w.timestep();
    SnapshotSchedule sched(w, {30.5 * dt, 10.5 * dt}, t0);
    std::vector<ParticleSnapshot> out;
    for (int k = 0; k < 40; ++k) {
        w.step(ctx);
        sched.poll(w, out);
    }
    ASSERT_EQ(out.size(), 2u);
    EXPECT_EQ(out[0].label, "t1");
    EXPECT_EQ(out[1].label, "t2");
    EXPECT_GE(out[0].time_s, 10.5 * dt);
    EXPECT_LT(out[0].time_s, 11.5 * dt + 1e-15);
    EXPECT_GE(out[1].time_s, 30.5 * dt);
    EXPECT_LT(out[1].time_s, 31.5 * dt + 1e-15);
}

}  // namespace
}  // namespace demcal
