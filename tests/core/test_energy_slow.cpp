// Long energy-conservation run (10^5 steps of 1024 disks): labelled slow, release build only.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "tests/core/world_fixture.h"

using namespace demcal;
using namespace demcal::test;

namespace {

constexpr double r = 1e-3;



}  // namespace

TEST(Energy, UndampedBondedPackingDoesNotDrift) {
    // 32 x 32 = 1024 bonded disks vibrating with beta = 0, alpha = 0 for 1e5 steps.
    CustomDef d = bonded_lattice(32, 32, r, 1e-4, 1e-3, 7);
    World w = build_world(d);
    ASSERT_GE(w.bodies().size(), 1000u);
    const std::vector<double> e = energy_series(w, 100000, 10);
    const std::size_t window = 1000;  // 1e4 steps
    const double first = mean(e, 0, window), last = mean(e, e.size() - window, e.size());
    EXPECT_NEAR(last, first, 1e-4 * std::abs(first)) << "relative drift " << (last - first) / first;
    EXPECT_EQ(w.bond_counts().intact, w.contacts().size());
}

