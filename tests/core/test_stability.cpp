// Stability at the automatic timestep for strong damping, and detection of a forced unstable
// step (physics.md §7).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "tests/core/world_fixture.h"

using namespace demcal;
using namespace demcal::test;

class DampedStability : public ::testing::TestWithParam<double> {};

TEST_P(DampedStability, StaysBoundedAtTheAutomaticTimestep) {
    const double beta = GetParam();
    CustomDef d = bonded_lattice(10, 10, 1e-3, 1e-4, 1e-2, 5);
    d.model.linear.dp_nratio = beta;
    d.model.linear.dp_sratio = std::min(beta, 1.0);
    World w = build_world(d);
    const double e0 = w.energy().stored();
    RunContext ctx;
    ASSERT_NO_THROW(w.run(5000, ctx));
    const double e1 = w.energy().stored();
    EXPECT_TRUE(std::isfinite(e1));
    EXPECT_LE(e1, 1.001 * e0);  // damping only removes energy
    // the timestep shrinks with damping as sqrt(1+b^2) - b (physics.md §7)
    CustomDef und = d;
    und.model.linear.dp_nratio = 0.0;
    und.model.linear.dp_sratio = 0.0;
    const double ratio = w.timestep() / build_world(und).timestep();
    // at most PFC's per-contact bound for an interior disk (six contacts, normal springs
    // inflated by the dashpot), and not absurdly smaller
    const double m = 2500.0 * pi * 1e-6, kn = 55e9, f = dashpot_timestep_factor(beta);
    EXPECT_LE(w.timestep(), 0.8 * std::sqrt(m / (6.0 * kn / (f * f))) * (1.0 + 1e-12));
    EXPECT_GE(ratio, 0.3 * f);
}

INSTANTIATE_TEST_SUITE_P(Betas, DampedStability, ::testing::Values(0.0, 0.5, 1.0, 2.0, 5.0));

TEST(Stability, TimestepAboveTheDampedLimitFailsWithAClearError) {
    CustomDef d = bonded_lattice(10, 10, 1e-3, 1e-4, 1e-3, 5);
    d.model.linear.dp_nratio = 2.0;
    World probe = build_world(d);
    d.timestep = 4.0 * probe.critical_timestep();
    World w = build_world(d);
    RunContext ctx;
    try {
        w.run(20000, ctx);
        FAIL() << "an unstable run was not detected";
    } catch (const RunError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("step"), std::string::npos) << what;
        EXPECT_NE(what.find("dp_nratio = 2"), std::string::npos) << what;
        EXPECT_NE(what.find("stability"), std::string::npos) << what;
    }
    // nothing non-finite is left visible in the world's result quantities
}

TEST(Stability, SingleDiskAndEmptyContactWorldsRun) {
    CustomDef d = disk_pair(1e-3, 0.5);
    d.disks.pop_back();
    d.disks[0].vx = 1.0;
    World w = build_world(d);
    RunContext ctx;
    w.run(100, ctx);
    EXPECT_NEAR(w.bodies().x[0], w.time() * 1.0, 1e-12);
    EXPECT_TRUE(std::isfinite(w.timestep()));
    EXPECT_GT(w.timestep(), 0.0);
}
