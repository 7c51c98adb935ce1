// Local (non-viscous) damping against the law derived from PFC's definition.
//
// PFC applies, per body and per degree of freedom, F_loc = -alpha |F| sign(v), F the unbalanced
// force (physics.md §2; Itasca documents the formulation with its damping commands, e.g.
// docs.itascacg.com/pfc700/pfc/rblock/doc/manual/commands/cmd_rblock_damping.html: "a damping
// force ... when the sign of the velocity changes for each degree of freedom").
//
// The law. A linear oscillator m x'' = -k x + F_loc, F = -k x. Over a half cycle from rest at +A
// to rest at -A', the velocity keeps one sign and |F| = k |x|, so the damping takes
// alpha k (A^2 + A'^2) / 2 while the stored energy falls from k A^2/2 to k A'^2/2:
//   A^2 - A'^2 = alpha (A^2 + A'^2)  =>  A' / A = sqrt((1 - alpha) / (1 + alpha)),
// and per full cycle the amplitude falls by (1 - alpha) / (1 + alpha) (exactly, not to first
// order; log decrement ln((1+alpha)/(1-alpha)) ~ 2 alpha, so alpha ~ pi zeta). For a chain in one
// normal mode phi, F_i = -lambda k phi_i q and v_i = phi_i q', so -alpha |F_i| sign(v_i) =
// -alpha lambda k phi_i |q| sign(q'): the damping keeps the mode shape and the modal amplitude q
// obeys the same law. The explicit scheme evaluates sign(v) at the half step; at 400 steps per
// period that shifts the decay by well under the 5 % tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include "core/engine/world.h"
#include "tests/core/world_fixture.h"

namespace demcal {
namespace {

constexpr double r = 0.01;  // [m]

// A row of n bonded disks along x; the end disks fixed when `fixed_ends`, the first alone when not.
World bonded_row(int n, bool fixed_ends, double alpha, double period_steps) {
    WorldSettings s;
    s.model.kind = ContactModelKind::linearpbond;
    s.model.linear.emod = 1e3;  // the linear part (compression only) negligible: a symmetric spring
    s.model.linear.dp_nratio = s.model.linear.dp_sratio = 0.0;
    s.model.bond.pb_ten = s.model.bond.pb_coh = 1e12;
    World w(s);
    Bodies& b = w.bodies();
    for (int i = 0; i < n; ++i) b.add(2.0 * r * i, 0.0, r, 2500.0);
    b.fixed[0] = dof_all;
    if (fixed_ends) b.fixed[static_cast<std::size_t>(n - 1)] = dof_all;
    for (int i = 0; i < n; ++i) b.local_damping[static_cast<std::size_t>(i)] = alpha;
    w.refresh();
    w.install_bonds(1e-9, 1);
    // the bond's axial stiffness pb_emod (equal disks: kbar_n A = pb_emod t); the mass of one disk
    const double k = s.model.bond.pb_emod, m = b.mass[1];
    const double omega_max = fixed_ends ? 2.0 * std::sqrt(k / m) : std::sqrt(k / m);
    w.settings().timestep = 2.0 * test::pi / omega_max / period_steps;
    w.refresh();
    return w;
}

// Successive maxima of q(t) (sampled every step): their ratios per cycle.
std::vector<double> maxima(const std::vector<double>& q) {
    std::vector<double> out;
    for (std::size_t i = 1; i + 1 < q.size(); ++i)
        if (q[i] > q[i - 1] && q[i] >= q[i + 1] && q[i] > 0.0) out.push_back(q[i]);
    return out;
}

void expect_decay_per_cycle(const std::vector<double>& q, double alpha) {
    const std::vector<double> peaks = maxima(q);
    ASSERT_GE(peaks.size(), 3u);
    const double law = (1.0 - alpha) / (1.0 + alpha);
    for (std::size_t k = 1; k < std::min<std::size_t>(peaks.size(), 5); ++k)
        EXPECT_NEAR(peaks[k] / peaks[k - 1], law, 0.05 * law) << "alpha " << alpha << " cycle " << k;
}

TEST(LocalDamping, SingleOscillatorLosesTheDerivedShareEachCycle) {
    for (double alpha : {0.05, 0.2, 0.7}) {
        World w = bonded_row(2, false, alpha, 400.0);
        Bodies& b = w.bodies();
        b.vx[1] = 1e-3;  // a kick along the bond
        const double x0 = b.x[1];
        RunContext ctx;
        std::vector<double> q;
        for (int s = 0; s < 400 * 6; ++s) {
            w.step(ctx);
            q.push_back(b.x[1] - x0);
        }
        expect_decay_per_cycle(q, alpha);
    }
}

TEST(LocalDamping, ChainInItsFirstModeDecaysByTheSameLaw) {
    const int n = 12;
    for (double alpha : {0.1, 0.5}) {
        World w = bonded_row(n, true, alpha, 400.0);
        Bodies& b = w.bodies();
        std::vector<double> phi(n), x0(n);
        for (int i = 0; i < n; ++i) {
            phi[static_cast<std::size_t>(i)] = std::sin(test::pi * i / (n - 1));
            x0[static_cast<std::size_t>(i)] = b.x[static_cast<std::size_t>(i)];
            b.vx[static_cast<std::size_t>(i)] = 1e-3 * phi[static_cast<std::size_t>(i)];
        }
        // the first mode is ~ (n - 1) / pi times slower than the fastest: run enough steps
        const double ratio = std::sin(test::pi / (2.0 * (n - 1)));  // omega_1 / omega_max
        const int per_cycle = static_cast<int>(400.0 / ratio);
        RunContext ctx;
        std::vector<double> q;
        for (int s = 0; s < per_cycle * 5; ++s) {
            w.step(ctx);
            double num = 0.0, den = 0.0;
            for (int i = 0; i < n; ++i) {
                const auto k = static_cast<std::size_t>(i);
                num += phi[k] * (b.x[k] - x0[k]);
                den += phi[k] * phi[k];
            }
            q.push_back(num / den);
        }
        expect_decay_per_cycle(q, alpha);
    }
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// While every alpha is 0, World::damping leaves its stage out once it has written +0 to every
// damping term, and Verlet adds +0.0 instead of loading them. The reference is the same world
// given writable access to its bodies before every step, which makes both stages run in full:
// every bit must agree, through damped -> undamped -> damped phases, non-periodic (the vectorised
// Verlet) and periodic (the scalar loop). The first undamped step must clear the terms, and the
// undamped phase must leave the local-damping energy where it was.
TEST(LocalDamping, TheStageLeftOutWithoutDampingChangesNoBit) {
    for (bool periodic : {false, true}) {
        const int n = 8;
        auto make = [&] {
            World w = bonded_row(n, false, 0.7, 400.0);
            if (periodic) {
                w.settings().periodic_x = std::make_pair(-r, 2.0 * r * n - r);
                w.refresh();
            }
            Bodies& b = w.bodies();
            b.vx[7] = 1e-3;
            b.vy[5] = -4e-4;
            b.omega[3] = 0.05;
            return w;
        };
        World lean = make(), full = make();
        RunContext ctx;
        auto phase = [&](double alpha, int steps) {
            for (World* w : {&lean, &full})
                for (double& a : w->bodies().local_damping) a = alpha;
            for (int k = 0; k < steps; ++k) {
                lean.step(ctx);
                (void)full.bodies();  // writable access: its next stages run in full
                full.step(ctx);
            }
        };
        auto expect_same = [&](const char* when) {
            const Bodies& a = std::as_const(lean).bodies();
            const Bodies& b = std::as_const(full).bodies();
            for (auto m : {&Bodies::x, &Bodies::y, &Bodies::vx, &Bodies::vy, &Bodies::omega, &Bodies::dfx,
                           &Bodies::dfy, &Bodies::dtorque, &Bodies::e_local})
                EXPECT_TRUE(same_bits(a.*m, b.*m)) << when << (periodic ? " (periodic)" : "");
            const double ea = lean.energy().balance(), eb = full.energy().balance();
            EXPECT_EQ(std::memcmp(&ea, &eb, sizeof ea), 0) << when;
        };
        phase(0.7, 300);
        expect_same("damped");
        const Bodies& b = std::as_const(lean).bodies();
        ASSERT_GT(std::abs(b.dfx[7]) + std::abs(b.dfy[5]) + std::abs(b.dtorque[3]), 0.0);
        phase(0.0, 1);
        for (std::size_t i = 0; i < b.size(); ++i) {
            EXPECT_EQ(b.dfx[i], 0.0);
            EXPECT_EQ(b.dfy[i], 0.0);
            EXPECT_EQ(b.dtorque[i], 0.0);
        }
        const double e_damped = std::as_const(lean).energy().local_damping;
        phase(0.0, 300);
        expect_same("undamped");
        EXPECT_EQ(std::as_const(lean).energy().local_damping, e_damped);
        // A damping term written through bodies() while the stage is left out: the next step
        // uses it and the stage runs again, clearing it, as it would without the shortcut.
        for (World* w : {&lean, &full}) w->bodies().dfx[2] = 1e-3;
        phase(0.0, 1);
        EXPECT_EQ(b.dfx[2], 0.0);
        phase(0.0, 50);
        expect_same("a damping term written while undamped");
        phase(0.7, 300);
        expect_same("damped again");
        EXPECT_GT(std::as_const(lean).energy().local_damping, e_damped);
    }
}

}  // namespace
}  // namespace demcal
