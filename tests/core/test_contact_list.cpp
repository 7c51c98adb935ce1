// The contact list after many rebuilds (the in-place merge of core/world.cpp): sorted, without
// duplicates, and holding every touching pair a brute-force search finds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <set>

#include "core/engine/world.h"

using namespace demcal;

TEST(ContactList, StaysSortedAndCompleteThroughRebuilds) {
    WorldSettings s;
    s.model.kind = ContactModelKind::linear;
    s.model.linear.fric = 0.3;
    s.model.linear.dp_nratio = 0.1;
    World w(s);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double r = 1e-3, pitch = 2.0 * r * 0.999;  // a lattice of slight overlaps, shaken hard
    for (int j = 0; j < 40; ++j)
        for (int i = 0; i < 40; ++i) {
            const double x = pitch * (i + 0.5 * (j % 2)), y = pitch * 0.8660254 * j;
            const auto id = w.bodies().add(x, y, r * (1.0 - 0.1 * std::abs(u(rng))), 2500.0);
            w.bodies().vx[id] = 10.0 * u(rng);
            w.bodies().vy[id] = 10.0 * u(rng);
        }
    w.refresh();
    RunContext ctx;
    ctx.threads = 2;
    const std::uint64_t before = w.rebuild_count();
    for (int round = 0; round < 4; ++round) {
        w.run(500, ctx);
        const ContactStore& c = w.contacts();
        for (std::size_t k = 1; k < c.size(); ++k) ASSERT_LT(c.key[k - 1], c.key[k]) << "round " << round;
        std::set<std::uint64_t> listed(c.key.begin(), c.key.end());
        const Bodies& b = w.bodies();
        for (std::uint32_t i = 0; i < b.size(); ++i)
            for (std::uint32_t j = i + 1; j < b.size(); ++j) {
                const double dx = b.x[j] - b.x[i], dy = b.y[j] - b.y[i], rr = b.radius[i] + b.radius[j];
                if (dx * dx + dy * dy < rr * rr) {
                    ASSERT_TRUE(listed.count(pair_key(i, j))) << i << "-" << j;
                }
            }
    }
    std::printf("[ figures ] %llu rebuilds\n", static_cast<unsigned long long>(w.rebuild_count() - before));
    EXPECT_GT(w.rebuild_count() - before, 5u);  // the merge really ran, many times
}
