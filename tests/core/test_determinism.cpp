// Determinism (STYLE §11): thread count does not change a single bit, and a small bonded run
// reproduces a recorded state hash. A deliberate physics change updates kRecordedHash in the
// same commit (the test prints the new value).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <optional>
#include <random>

#include "tests/core/world_fixture.h"

#ifdef DEMCAL_HAVE_OPENMP
#include <omp.h>
#endif

using namespace demcal;
using namespace demcal::test;

namespace {

std::uint64_t fnv1a(const std::vector<double>& v, std::uint64_t h) {
    for (double x : v) {
        unsigned char bytes[sizeof(double)];
        std::memcpy(bytes, &x, sizeof x);
        for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
    }
    return h;
}

std::uint64_t state_hash(const World& w) {
    std::uint64_t h = 1469598103934665603ull;
    for (const auto* v : {&w.bodies().x, &w.bodies().y, &w.bodies().vx, &w.bodies().vy, &w.bodies().omega})
        h = fnv1a(*v, h);
    return h;
}

// 60 x 60 disks: enough contacts (~10^4) for the force loop to run in parallel.
World run_small(int threads) {
    CustomDef d = bonded_lattice(60, 60, 1e-3, 1e-4, 5e-2, 42);
    d.model.linear.dp_nratio = 0.2;
    d.model.linear.fric = 0.5;
    d.model.bond.pb_ten = 2e6;  // weak enough that some bonds break
    d.model.bond.pb_coh = 4e6;
    World w = build_world(d);
    RunContext ctx;
    ctx.threads = threads;
    w.run(600, ctx);
    return w;
}

// The world of d after `steps` steps on `threads` threads; prepare(w) runs before the steps.
template <class Prepare>
World run_world(const CustomDef& d, int threads, std::uint64_t steps, Prepare&& prepare) {
    World w = build_world(d);
    prepare(w);
    RunContext ctx;
    ctx.threads = threads;
    w.run(steps, ctx);
    return w;
}

constexpr std::uint64_t kRecordedHash = 10769912963125638363ull;  // set from the printed value on a physics change
// (issue 10: the normal increment is now the exact change of the gap, which the bonds and the
// dashpots of this run see every step; first closing steps load only their closed part; the
// switching corrections act where contacts open and close)

}  // namespace

TEST(Determinism, OneAndTwoThreadsAreBitIdentical) {
    const World a = run_small(1);
    const World b = run_small(2);
    EXPECT_EQ(state_hash(a), state_hash(b));
    EXPECT_EQ(a.bond_counts().broken_tension, b.bond_counts().broken_tension);
    // the dissipated energies, booked per block of contacts and added in block order
    // (ContactStore::dissipated), whatever the split of the blocks among the threads
    const EnergyLedger ea = a.energy(), eb = b.energy();
    EXPECT_GT(ea.dashpot, 0.0);
    EXPECT_GT(ea.slip, 0.0);
    EXPECT_GT(ea.bond_break, 0.0);
    for (auto [x, y] : {std::pair{ea.dashpot, eb.dashpot}, {ea.slip, eb.slip}, {ea.bond_break, eb.bond_break}})
        EXPECT_EQ(std::memcmp(&x, &y, sizeof x), 0) << x << " vs " << y;
    // The run exercises the parallel force loop's per-thread lists of switched contacts: enough
    // contacts for the loop to split, and contacts switching or carrying a defect at the end.
    EXPECT_GT(a.contacts().size(), 8192u);
    EXPECT_GT(a.switched_last_step(), 0u);
    EXPECT_EQ(a.switched_last_step(), b.switched_last_step());
    // The force stage's team probe (World::contact_forces) ran a one-thread window (at least
    // 2 stages) inside the 2-thread run, and the rest of the run on whichever was faster: the same
    // bits either way. Its first team window (at least 2 stages) always runs on the team.
    EXPECT_EQ(a.force_stages_on_one_thread(), 0u);
    EXPECT_GE(b.force_stages_on_one_thread(), 2u);
    EXPECT_LE(b.force_stages_on_one_thread(), 600u - 2u);
}

TEST(Determinism, LargeModelUsesEveryParallelLoopAndStaysBitIdentical) {
    // 17 000 disks: above the threshold at which the per-body loops (Verlet, local damping) run
    // in parallel too, with local damping on so its loop does work.
    CustomDef d = bonded_lattice(130, 130, 1e-3, 1e-4, 5e-2, 7);
    d.model.linear.dp_nratio = 0.2;
    auto damped = [](World& w) {
        for (std::size_t i = 0; i < w.bodies().size(); ++i) w.bodies().local_damping[i] = 0.3;
    };
    const World a = run_world(d, 1, 60, damped);
    const World b = run_world(d, 2, 60, damped);
    ASSERT_GT(a.bodies().size(), 16384u);
    EXPECT_EQ(state_hash(a), state_hash(b));
    EXPECT_GT(a.energy().local_damping, 0.0);
}

TEST(Determinism, LargeLoosePackingRebuildsOnTwoThreadsBitIdentically) {
    // 17 000 unbonded disks pushed apart by their overlaps and random velocities: the contact
    // list is rebuilt as they move, and above 16 384 bodies the neighbour search of each
    // rebuild runs on both threads (NeighborGrid::find_pairs). The same bits as one thread.
    CustomDef d = bonded_lattice(130, 130, 1e-3, 2e-3, 2.0, 11);
    d.model.kind = ContactModelKind::linear;
    d.bonds = BondMode::none;
    auto as_built = [](World&) {};
    const World a = run_world(d, 1, 400, as_built);
    const World b = run_world(d, 2, 400, as_built);
    ASSERT_GT(a.bodies().size(), 16384u);
    EXPECT_GE(a.rebuild_count(), 3u);  // rebuilt during the run, not only at the start
    EXPECT_EQ(b.rebuild_count(), a.rebuild_count());
    EXPECT_EQ(state_hash(a), state_hash(b));
}

TEST(Determinism, RandomBodyNumberingSplitsAcrossThreadsBitIdentically) {
    // Bodies numbered at random (as genesis numbers a specimen below 16 384 disks): most bodies
    // have contacts in both threads' ranges of the force loop, so their terms go through the
    // seam lists (World::contact_forces). 1, 2 and 3 threads: the same bits.
    auto run = [](int threads, std::size_t* seam_terms) {
        CustomDef d = bonded_lattice(60, 60, 1e-3, 1e-4, 5e-2, 42);
        d.model.linear.dp_nratio = 0.2;
        d.model.bond.pb_ten = 5e6;  // some bonds break, most hold
        d.model.bond.pb_coh = 1e7;
        std::mt19937_64 rng(9);
        std::shuffle(d.disks.begin(), d.disks.end(), rng);
        World w = build_world(d);
        RunContext ctx;
        ctx.threads = threads;
        std::size_t seams = 0;  // the most of a step (the team probe runs some steps on one thread)
        for (int k = 0; k < 300; ++k) {
            w.step(ctx);
            seams = std::max(seams, w.seam_terms_last_step());
        }
        if (seam_terms) *seam_terms = seams;
        std::cout << "[ report ] " << threads << " threads: " << w.contacts_touching() << " touching of "
                  << w.contacts().size() << " contacts, " << w.bond_counts().intact << " bonds, "
                  << seams << " seam terms (most of a step), " << w.force_stages_on_one_thread()
                  << " force stages on one thread\n";
        return w;
    };
    std::size_t seams2 = 0, seams1 = 0;
    const World a = run(1, &seams1);
    const World b = run(2, &seams2);
    const World c = run(3, nullptr);
    EXPECT_EQ(state_hash(a), state_hash(b));
    EXPECT_EQ(state_hash(a), state_hash(c));
    EXPECT_GT(a.bond_counts().broken_tension + a.bond_counts().broken_shear, 0u);
    EXPECT_EQ(seams1, 0u);
    EXPECT_GT(seams2, a.contacts().size() / 4);  // the seam path carries real work
}

TEST(Determinism, ATeamSmallerThanAskedRunsTheForceLoopOnOneThread) {
    // Inside an active parallel region a nested one gets a single thread whatever num_threads
    // asks: the force stage then has no owner table for its team and must run as one thread.
    const World a = run_small(1);
    std::optional<World> b;
#ifdef DEMCAL_HAVE_OPENMP
    omp_set_max_active_levels(1);  // libgomp's default; set so that an environment cannot change it
#endif
#pragma omp parallel num_threads(2)
    {
#pragma omp single
        b.emplace(run_small(2));
    }
    ASSERT_TRUE(b.has_value());
    EXPECT_EQ(state_hash(a), state_hash(*b));
    EXPECT_EQ(b->seam_terms_last_step(), 0u);  // no seam lists: one thread did it all
}

TEST(Determinism, SmallBondedRunReproducesRecordedHash) {
    const World w = run_small(1);
    EXPECT_GT(w.bond_counts().broken_tension + w.bond_counts().broken_shear, 0u);
    const std::uint64_t h = state_hash(w);
    std::cout << "[ report ] state hash " << h << "\n";
    EXPECT_EQ(h, kRecordedHash);
}
