// Numerics at the extremes (issue: stability at the extremes): each case either runs stably
// with finite, sensible output or fails fast with a clear error — never NaN in a result.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "tests/core/world_fixture.h"

using namespace demcal;
using namespace demcal::test;

namespace {

// Runs a bonded lattice with the given tweak; checks finiteness and that the undamped or damped
// run does not create energy.
void expect_stable(CustomDef d, int steps = 3000) {
    World w = build_world(d);
    const double e0 = w.energy().stored();
    RunContext ctx;
    ASSERT_NO_THROW(w.run(static_cast<std::uint64_t>(steps), ctx));
    const EnergyLedger e = w.energy();
    EXPECT_TRUE(std::isfinite(e.balance()));
    EXPECT_TRUE(std::isfinite(w.timestep()) && w.timestep() > 0.0);
    EXPECT_LE(e.stored(), 1.001 * e0 + 1e-30);
    for (double x : w.bodies().x) ASSERT_TRUE(std::isfinite(x));
}

}  // namespace

TEST(Extremes, ShearDampingZeroAndOneWithNormalDampingUpToFive) {
    for (double bn : {0.0, 1.0, 2.0, 5.0}) {
        for (double bs : {0.0, 1.0}) {
            CustomDef d = bonded_lattice(8, 8, 1e-3, 1e-4, 1e-2, 3);
            d.model.linear.dp_nratio = bn;
            d.model.linear.dp_sratio = bs;
            SCOPED_TRACE("dp_nratio " + std::to_string(bn) + ", dp_sratio " + std::to_string(bs));
            expect_stable(d);
        }
    }
}

TEST(Extremes, TinyAndHugeParticles) {
    for (double r : {5e-6, 0.5}) {  // d_max 10 um and 1 m
        CustomDef d = bonded_lattice(8, 8, r, 1e-4, 1e-2, 4);
        d.model.linear.dp_nratio = 0.2;
        SCOPED_TRACE("radius " + std::to_string(r));
        expect_stable(d);
        // the timestep scales with the radius (k ~ E* t, m ~ rho r^2): dt ~ r
        const double dt = build_world(d).timestep();
        EXPECT_NEAR(dt / r, build_world(bonded_lattice(8, 8, 1e-3, 1e-4, 1e-2, 4)).timestep() / 1e-3,
                    0.05 * dt / r);
    }
}

TEST(Extremes, StiffnessRatioAndFriction) {
    for (double kr : {0.1, 10.0}) {
        CustomDef d = bonded_lattice(8, 8, 1e-3, 1e-4, 1e-2, 5);
        d.model.linear.kratio = kr;
        d.model.bond.pb_kratio = kr;
        SCOPED_TRACE("kratio " + std::to_string(kr));
        expect_stable(d);
    }
    CustomDef d = bonded_lattice(8, 8, 1e-3, 1e-4, 1e-2, 6);
    d.model.kind = ContactModelKind::linear;  // unbonded, frictionless
    d.bonds = BondMode::none;
    d.model.linear.fric = 0.0;
    expect_stable(d);
}

TEST(Extremes, StiffWallOfATeraPascal) {
    // A platen of 10^12 Pa pressing a lattice: the ball-wall stiffness (2 E_w) sets the timestep.
    CustomDef d = bonded_lattice(6, 6, 1e-3, 1e-4, 0.0, 7);
    WallDef top;
    const double y_top = 2e-3 * (1.0 - 1e-4) * std::sqrt(3.0) / 2.0 * 5.0 + 1e-3;  // top disks' edge
    top.p0 = {-0.01, y_top + 5e-7};
    top.p1 = {0.03, y_top + 5e-7};
    top.velocity = {0.0, -0.05};
    top.material.emod = 1e12;
    d.walls = {top};
    World w = build_world(d);
    RunContext ctx;
    ASSERT_NO_THROW(w.run(4000, ctx));
    const EnergyLedger e = w.energy();
    EXPECT_TRUE(std::isfinite(e.balance()));
    EXPECT_GT(e.boundary_work, 0.0);
    EXPECT_LT(w.timestep(), std::sqrt(2500.0 * pi * 1e-6 / (2.0 * 1e12)));  // below sqrt(m / k_wall)
}

TEST(Extremes, TwoDiskBondedModelRuns) {
    CustomDef d = disk_pair(1e-3, 0.0);
    d.model.kind = ContactModelKind::linearpbond;
    d.bonds = BondMode::pairs;
    d.bond_pairs = {{0, 1}};
    d.disks[1].vx = 0.01;
    World w = build_world(d);
    RunContext ctx;
    w.run(2000, ctx);
    EXPECT_TRUE(std::isfinite(w.energy().balance()));
    // momentum is conserved exactly (internal forces only)
    EXPECT_NEAR(w.synced_velocity(0).x + w.synced_velocity(1).x, 0.01, 1e-12);
}
