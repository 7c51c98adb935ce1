// verlet_bodies and damp_bodies (core/engine/body_update.h, vectorised) against the scalar loops
// they replaced, bit for bit, over bodies with every combination of fixed degrees of freedom,
// damped and undamped, at rest and moving, on ranges that do not start at a chunk boundary.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "core/engine/body_update.h"
#include "core/engine/min_image.h"

using namespace demcal;

namespace {

Bodies random_bodies(std::size_t n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Bodies b;
    for (std::size_t i = 0; i < n; ++i) {
        const auto id = b.add(u(rng), u(rng), 1e-3 * (1.5 + u(rng)), 2500.0);
        b.fixed[id] = static_cast<std::uint8_t>(i % 8);  // every combination of x, y, rot
        b.local_damping[id] = (i / 8) % 3 == 0 ? 0.0 : 0.7;
        // zero velocities and forces now and then: the sign rules of the damping
        b.vx[id] = (i % 5 == 0) ? 0.0 : u(rng);
        b.vy[id] = (i % 7 == 0) ? -0.0 : u(rng);
        b.omega[id] = (i % 11 == 0) ? 0.0 : 100.0 * u(rng);
        b.fx[id] = (i % 13 == 0) ? 0.0 : u(rng);
        b.fy[id] = u(rng);
        b.torque[id] = 1e-3 * u(rng);
        b.dfx[id] = 0.3 * u(rng);
        b.dfy[id] = 0.3 * u(rng);
        b.dtorque[id] = 1e-4 * u(rng);
        b.e_local[id] = (i % 2 == 0) ? 0.0 : u(rng);  // from 0, the new term's every bit shows
        b.x_ref[id] = b.x[id] + 1e-4 * u(rng);
        b.y_ref[id] = b.y[id] + 1e-4 * u(rng);
    }
    return b;
}

// The former World::integrate loops: non-periodic (period 0), or periodic along x over
// [lo, lo + period), where a position wraps and the displacement is the minimum image.
double scalar_verlet(Bodies& b, std::size_t i0, std::size_t i1, double dt, double lo = 0.0, double period = 0.0) {
    double max_d2 = 0.0;
    for (std::size_t i = i0; i < i1; ++i) {
        const std::uint8_t fixed = b.fixed[i];
        if (!(fixed & dof_x)) b.vx[i] += dt * (b.fx[i] + b.dfx[i]) * b.inv_mass[i];
        if (!(fixed & dof_y)) b.vy[i] += dt * (b.fy[i] + b.dfy[i]) * b.inv_mass[i];
        if (!(fixed & dof_rot)) b.omega[i] += dt * (b.torque[i] + b.dtorque[i]) * b.inv_inertia[i];
        b.fx[i] = b.fy[i] = b.torque[i] = 0.0;  // used: the next stage sums from +0
        b.x[i] += dt * b.vx[i];
        b.y[i] += dt * b.vy[i];
        double ddx = b.x[i] - b.x_ref[i];
        if (period > 0.0) {
            if (b.x[i] < lo || b.x[i] >= lo + period) b.x[i] -= period * std::floor((b.x[i] - lo) / period);
            ddx = min_image(b.x[i] - b.x_ref[i], period);
        }
        const double ddy = b.y[i] - b.y_ref[i];
        max_d2 = std::max(max_d2, ddx * ddx + ddy * ddy);
    }
    return max_d2;
}

// The former World::damping loop.
void scalar_damping(Bodies& b, std::size_t i0, std::size_t i1, double dt) {
    for (std::size_t i = i0; i < i1; ++i) {
        const double alpha = b.local_damping[i];
        if (alpha == 0.0) {
            b.dfx[i] = b.dfy[i] = b.dtorque[i] = 0.0;
            continue;
        }
        auto damp = [&](double f, double v) {
            const double m = std::copysign(alpha * std::abs(f), -v);
            return v == 0.0 ? 0.0 : m;
        };
        b.dfx[i] = (b.fixed[i] & dof_x) ? 0.0 : damp(b.fx[i], b.vx[i]);
        b.dfy[i] = (b.fixed[i] & dof_y) ? 0.0 : damp(b.fy[i], b.vy[i]);
        b.dtorque[i] = (b.fixed[i] & dof_rot) ? 0.0 : damp(b.torque[i], b.omega[i]);
        const double h = 0.5 * dt;
        const double vx = b.vx[i] + h * (b.fx[i] + b.dfx[i]) * b.inv_mass[i];
        const double vy = b.vy[i] + h * (b.fy[i] + b.dfy[i]) * b.inv_mass[i];
        const double w = b.omega[i] + h * (b.torque[i] + b.dtorque[i]) * b.inv_inertia[i];
        b.e_local[i] -= (b.dfx[i] * vx + b.dfy[i] * vy + b.dtorque[i] * w) * dt;
    }
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void expect_same_bodies(const Bodies& a, const Bodies& b) {
    EXPECT_TRUE(same_bits(a.vx, b.vx));
    EXPECT_TRUE(same_bits(a.vy, b.vy));
    EXPECT_TRUE(same_bits(a.omega, b.omega));
    EXPECT_TRUE(same_bits(a.x, b.x));
    EXPECT_TRUE(same_bits(a.y, b.y));
    EXPECT_TRUE(same_bits(a.fx, b.fx));
    EXPECT_TRUE(same_bits(a.fy, b.fy));
    EXPECT_TRUE(same_bits(a.torque, b.torque));
    EXPECT_TRUE(same_bits(a.dfx, b.dfx));
    EXPECT_TRUE(same_bits(a.dfy, b.dfy));
    EXPECT_TRUE(same_bits(a.dtorque, b.dtorque));
    EXPECT_TRUE(same_bits(a.e_local, b.e_local));
}

}  // namespace

TEST(BodyUpdate, VerletEqualsTheScalarLoopBitForBit) {
    const double dt = 3.7e-6;
    for (const auto& [i0, i1] : {std::pair<std::size_t, std::size_t>{0, 1000}, {37, 611}, {5, 6}, {9, 9}}) {
        Bodies ref = random_bodies(1000, 21);
        Bodies vec = ref;
        const double want = scalar_verlet(ref, i0, i1, dt);
        const double got = verlet_bodies(vec, i0, i1, dt);
        EXPECT_EQ(std::memcmp(&want, &got, sizeof want), 0) << "range " << i0 << ".." << i1;
        expect_same_bodies(ref, vec);
    }
}

// With every damping term +0 (an undamped world after its first damping stage), the variant that
// adds +0.0 without loading them gives the same bits as the loop that loads them, signed zeros of
// the forces and velocities included.
TEST(BodyUpdate, VerletWithoutDampingTermsEqualsTheLoopOverZeroTerms) {
    const double dt = 3.7e-6;
    for (const auto& [i0, i1] : {std::pair<std::size_t, std::size_t>{0, 1000}, {37, 611}, {5, 6}}) {
        Bodies ref = random_bodies(1000, 23);
        for (std::size_t i = 0; i < ref.size(); ++i) {
            ref.dfx[i] = ref.dfy[i] = ref.dtorque[i] = 0.0;
            if (i % 3 == 0) ref.fx[i] = ref.fy[i] = ref.torque[i] = -0.0;
            if (i % 6 == 0) ref.vx[i] = ref.vy[i] = ref.omega[i] = -0.0;
        }
        Bodies vec = ref;
        const double want = scalar_verlet(ref, i0, i1, dt);
        const double got = verlet_bodies(vec, i0, i1, dt, /*undamped=*/true);
        EXPECT_EQ(std::memcmp(&want, &got, sizeof want), 0) << "range " << i0 << ".." << i1;
        expect_same_bodies(ref, vec);
    }
}

// Positions in [-1, 1) wrapped into [-0.3, 0.4): most bodies leave it and wrap, some by several
// periods, and four sit on its ends; their references sit within half a period, across the seam (one period away), at the
// minimum image's edges, and far (over 1.5 periods: min_image's call to round, left to a scalar
// pass). The largest displacement is all a range returns, so the first 64 bodies also run one by
// one: each body's own image then shows.
TEST(BodyUpdate, PeriodicVerletEqualsTheScalarLoopBitForBit) {
    const double dt = 3.7e-6, lo = -0.3, period = 0.7;
    std::vector<std::pair<std::size_t, std::size_t>> ranges = {{0, 1000}, {37, 611}, {9, 9}};
    for (std::size_t i = 0; i < 64; ++i) ranges.emplace_back(i, i + 1);
    for (bool undamped : {false, true}) {
        for (const auto& [i0, i1] : ranges) {
            Bodies ref = random_bodies(1000, 24);
            for (std::size_t i = 0; i < ref.size(); ++i) {
                // where the new x will be wrapped to, then a reference near it, one period off, at
                // the image's edges (0.5 and 1.5 periods, both signs) or 2.3 periods off
                const double x_new = ref.x[i] + dt * ref.vx[i];
                const double home = x_new - period * std::floor((x_new - lo) / period);
                const double offsets[] = {1e-4, -2e-4, period, -period, 0.5 * period, -0.5 * period,
                                          1.5 * period, -1.5 * period, 2.3 * period};
                ref.x_ref[i] = home + offsets[i % 9];
                if (undamped) ref.dfx[i] = ref.dfy[i] = ref.dtorque[i] = 0.0;
            }
            // bodies at rest on the interval's ends: lo stays, lo + period wraps to lo
            for (std::size_t i : {3u, 4u, 40u, 41u}) {
                ref.x[i] = (i % 2 == 0) ? lo + period : lo;
                ref.vx[i] = ref.fx[i] = ref.dfx[i] = 0.0;
                ref.x_ref[i] = lo + 0.25 * period;
            }
            Bodies vec = ref;
            const double want = scalar_verlet(ref, i0, i1, dt, lo, period);
            const double got = verlet_bodies_periodic(vec, i0, i1, dt, lo, period, undamped);
            EXPECT_EQ(std::memcmp(&want, &got, sizeof want), 0) << "range " << i0 << ".." << i1 << " " << got;
            expect_same_bodies(ref, vec);
        }
    }
}

TEST(BodyUpdate, DampingEqualsTheScalarLoopBitForBit) {
    const double dt = 3.7e-6;
    for (const auto& [i0, i1] : {std::pair<std::size_t, std::size_t>{0, 1000}, {37, 611}, {5, 6}, {9, 9}}) {
        Bodies ref = random_bodies(1000, 22);
        Bodies vec = ref;
        scalar_damping(ref, i0, i1, dt);
        damp_bodies(vec, i0, i1, dt);
        expect_same_bodies(ref, vec);
    }
}
