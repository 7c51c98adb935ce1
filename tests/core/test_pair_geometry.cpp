// block_geometry (core/engine/pair_geometry.h, vectorised) against the scalar formula of one
// contact it replaced, bit for bit: on this machine the AVX-512 build of the loop runs; and the
// fused gather + geometry of a non-periodic world against the two steps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <algorithm>
#include <random>
#include <vector>

#include "core/engine/pair_geometry.h"
#include "core/engine/vec2.h"

using namespace demcal;

namespace {

struct Reference {
    double gap, nx, ny, r1x, r1y, d_dn, d_ds, d_theta;
};

// The former per-contact code (World's pair_geometry before issue 12's vectorisation).
Reference scalar_geometry(const GeometryBlock& in, std::size_t k, double dt, bool at_rest) {
    const double dx = in.dx[k], dy = in.dy[k];
    const double dist = std::sqrt(dx * dx + dy * dy);
    const double gap = dist - in.ri[k] - in.rj[k];
    const Vec2 n = dist > 0.0 ? Vec2{dx / dist, dy / dist} : Vec2{1.0, 0.0};
    const Vec2 t = n.perp();
    const Vec2 r1 = n * (in.ri[k] + 0.5 * gap);
    const Vec2 r2 = r1 - Vec2{dx, dy};
    Reference out{gap, n.x, n.y, r1.x, r1.y, 0.0, 0.0, 0.0};
    if (at_rest) return out;
    const Vec2 v1{in.vxi[k] - in.wi[k] * r1.y, in.vyi[k] + in.wi[k] * r1.x};
    const Vec2 v2{in.vxj[k] - in.wj[k] * r2.y, in.vyj[k] + in.wj[k] * r2.x};
    const Vec2 vrel = v2 - v1;
    const double ddx = dt * (in.vxj[k] - in.vxi[k]), ddy = dt * (in.vyj[k] - in.vyi[k]);
    const double ox = dx - ddx, oy = dy - ddy;
    const double dist_old = std::sqrt(ox * ox + oy * oy);
    out.d_dn = (ddx * ddx + ddy * ddy - 2.0 * (dx * ddx + dy * ddy)) / (dist_old + dist);
    out.d_ds = vrel.dot(t) * dt;
    out.d_theta = (in.wj[k] - in.wi[k]) * dt;
    return out;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// bond constants with a kratio that does not divide exactly
const BondStiffness bond{0.9, 55e9, 1.7};

void fill_random(GeometryBlock& g, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> pos(-3e-3, 3e-3), rad(0.5e-3, 1.5e-3), vel(-2.0, 2.0),
        spin(-500.0, 500.0);
    for (std::size_t k = 0; k < GeometryBlock::capacity; ++k) {
        g.dx[k] = pos(rng);
        g.dy[k] = pos(rng);
        g.ri[k] = rad(rng);
        g.rj[k] = rad(rng);
        g.vxi[k] = vel(rng);
        g.vyi[k] = vel(rng);
        g.vxj[k] = vel(rng);
        g.vyj[k] = vel(rng);
        g.wi[k] = spin(rng);
        g.wj[k] = spin(rng);
    }
}

// A bond's configuration as install_bond computes it for disks of radii ri, rj.
ContactConfig installed_bond(const BondStiffness& stiffness, double ri, double rj) {
    ContactConfig cfg;
    ContactState st;
    BondDef def;
    def.pb_rmul = stiffness.pb_rmul;
    def.pb_emod = stiffness.pb_emod;
    def.pb_kratio = stiffness.pb_kratio;
    install_bond(def, ri, rj, 1e6, 1e6, cfg, st);
    return cfg;
}

void expect_block_matches(const GeometryBlock& g, std::size_t n, double dt, bool at_rest,
                          const BondStiffness& stiffness = bond) {
    for (std::size_t k = 0; k < n; ++k) {
        const Reference r = scalar_geometry(g, k, dt, at_rest);
        ASSERT_TRUE(same_bits(g.gap[k], r.gap)) << k;
        ASSERT_TRUE(same_bits(g.nx[k], r.nx)) << k;
        ASSERT_TRUE(same_bits(g.ny[k], r.ny)) << k;
        ASSERT_TRUE(same_bits(g.r1x[k], r.r1x)) << k;
        ASSERT_TRUE(same_bits(g.r1y[k], r.r1y)) << k;
        ASSERT_TRUE(same_bits(g.d_dn[k], r.d_dn)) << k;
        ASSERT_TRUE(same_bits(g.d_ds[k], r.d_ds)) << k;
        ASSERT_TRUE(same_bits(g.d_theta[k], r.d_theta)) << k;
        // the bond's geometry, as install_bond computes it
        const ContactConfig cfg = installed_bond(stiffness, g.ri[k], g.rj[k]);
        ASSERT_TRUE(same_bits(g.pb_radius[k], cfg.pb_radius)) << k;
        ASSERT_TRUE(same_bits(g.pb_inertia[k], cfg.pb_inertia)) << k;
        ASSERT_TRUE(same_bits(g.pb_kn_area[k], cfg.pb_kn_area)) << k;
        ASSERT_TRUE(same_bits(g.pb_ks_area[k], cfg.pb_ks_area)) << k;
        ASSERT_TRUE(same_bits(g.pb_kn_inertia[k], cfg.pb_kn_inertia)) << k;
        ASSERT_TRUE(same_bits(2.0 * g.pb_radius[k], cfg.pb_area)) << k;
    }
}

}  // namespace

TEST(PairGeometry, VectorisedBlockEqualsTheScalarFormulaBitForBit) {
    std::mt19937_64 rng(12);
    GeometryBlock g;
    for (int round = 0; round < 2000; ++round) {
        fill_random(g, rng);
        // every length of the last, partial block, and the full one
        const std::size_t n = round % 2 ? GeometryBlock::capacity : 1 + static_cast<std::size_t>(round) % GeometryBlock::capacity;
        const double dt = 1e-7 * (1.0 + round % 7);
        block_geometry(g, n, dt, false, bond, true);
        expect_block_matches(g, n, dt, false);
    }
}

TEST(PairGeometry, AUnitBondKratioGivesTheSameBitsWithoutItsDivision) {
    // pb_kratio = 1 (the paper's) takes the build without the shear stiffness's division: both
    // loops must still give install_bond's bond geometry, bit for bit.
    const BondStiffness unit{0.9, 55e9, 1.0};
    std::mt19937_64 rng(14);
    GeometryBlock g;
    for (int round = 0; round < 200; ++round) {
        fill_random(g, rng);
        const double dt = 1e-7 * (1.0 + round % 5);
        block_geometry(g, GeometryBlock::capacity, dt, false, unit, true);
        expect_block_matches(g, GeometryBlock::capacity, dt, false, unit);
    }
    // the fused gather over bodies, as in PairGeometry.FusedGatherEqualsGatherThenGeometryBitForBit
    Bodies b;
    std::uniform_real_distribution<double> pos(0.0, 1e-2), rad(0.5e-3, 1.5e-3), vel(-2.0, 2.0);
    for (int i = 0; i < 300; ++i) {
        const auto id = b.add(pos(rng), pos(rng), rad(rng), 2650.0);
        b.vx[id] = vel(rng);
        b.vy[id] = vel(rng);
        b.omega[id] = 100.0 * vel(rng);
    }
    std::vector<std::uint64_t> keys;
    for (std::uint32_t i = 0; i + 7 < 300 && keys.size() < GeometryBlock::capacity; ++i) keys.push_back(pair_key(i, i + 7));
    GeometryBlock fused;
    gather_block_geometry(b, keys.data(), 0, keys.size(), false, 0.0, 1e-7, false, unit, true, fused);
    GeometryBlock two;
    gather_block(b, keys.data(), 0, keys.size(), false, 0.0, two);
    block_geometry(two, keys.size(), 1e-7, false, bond, true);  // kratio 1.7: a different shear stiffness
    for (std::size_t k = 0; k < keys.size(); ++k) {
        const ContactConfig cfg = installed_bond(unit, b.radius[key_first(keys[k])], b.radius[key_second(keys[k])]);
        ASSERT_TRUE(same_bits(fused.pb_ks_area[k], cfg.pb_ks_area)) << k;
        ASSERT_TRUE(same_bits(fused.pb_kn_area[k], cfg.pb_kn_area)) << k;
        ASSERT_TRUE(same_bits(fused.pb_kn_inertia[k], cfg.pb_kn_inertia)) << k;
        ASSERT_TRUE(same_bits(fused.gap[k], two.gap[k])) << k;
        ASSERT_TRUE(same_bits(fused.d_dn[k], two.d_dn[k])) << k;
        ASSERT_FALSE(same_bits(fused.pb_ks_area[k], two.pb_ks_area[k])) << k;
    }
}

TEST(PairGeometry, CoincidentCentresTakeTheXAxisAndRestIsStill) {
    std::mt19937_64 rng(5);
    GeometryBlock g;
    fill_random(g, rng);
    g.dx[3] = g.dy[3] = 0.0;         // coincident centres: n = (1, 0), no NaN
    g.dx[7] = 1e-200, g.dy[7] = 0.0;  // the squares underflow: dist = 0 as well
    block_geometry(g, GeometryBlock::capacity, 1e-7, false, bond, true);
    expect_block_matches(g, GeometryBlock::capacity, 1e-7, false);
    EXPECT_EQ(g.nx[3], 1.0);
    EXPECT_EQ(g.ny[3], 0.0);
    EXPECT_EQ(g.nx[7], 1.0);
    EXPECT_TRUE(std::isfinite(g.d_dn[3]));
    // a force evaluation at rest: geometry, no increments
    fill_random(g, rng);
    block_geometry(g, 40, 1e-7, true, bond, true);
    expect_block_matches(g, 40, 1e-7, true);
    EXPECT_EQ(g.d_dn[0], 0.0);
    EXPECT_EQ(g.d_theta[39], 0.0);
}

TEST(PairGeometry, FusedGatherEqualsGatherThenGeometryBitForBit) {
    // random disks and random pairs of them, non-periodic and periodic along x (a period of 2.5 mm
    // over centres in +-3 mm: pairs within half a period, across the seam and beyond 1.5 periods)
    std::mt19937_64 rng(8);
    std::uniform_real_distribution<double> pos(-3e-3, 3e-3), rad(0.5e-3, 1.5e-3), vel(-2.0, 2.0), spin(-500.0, 500.0);
    Bodies b;
    for (int k = 0; k < 300; ++k) {
        b.add(pos(rng), pos(rng), rad(rng), 2650.0);
        b.vx.back() = vel(rng), b.vy.back() = vel(rng), b.omega.back() = spin(rng);
    }
    std::uniform_int_distribution<std::uint32_t> body(0, 299);
    std::vector<std::uint64_t> keys;
    for (int k = 0; k < 1000; ++k) {
        std::uint32_t i = body(rng), j = body(rng);
        if (i == j) continue;
        if (i > j) std::swap(i, j);
        keys.push_back(pair_key(i, j));
    }
    for (const auto& [periodic, period] : {std::pair{false, 0.0}, {true, 2.5e-3}}) {
        for (const bool at_rest : {false, true}) {
            for (std::size_t c0 = 0; c0 + 1 < keys.size(); c0 += GeometryBlock::capacity) {
                const std::size_t n = std::min(GeometryBlock::capacity, keys.size() - c0);
                GeometryBlock two, fused;
                gather_block(b, keys.data(), c0, n, periodic, period, two);
                block_geometry(two, n, 1e-7, at_rest, bond, true);
                gather_block_geometry(b, keys.data(), c0, n, periodic, period, 1e-7, at_rest, bond, true, fused);
                for (std::size_t k = 0; k < n; ++k) {
                    for (auto [p, q] : {std::pair{two.dx[k], fused.dx[k]}, {two.dy[k], fused.dy[k]}, {two.gap[k], fused.gap[k]},
                                        {two.nx[k], fused.nx[k]}, {two.ny[k], fused.ny[k]}, {two.r1x[k], fused.r1x[k]},
                                        {two.r1y[k], fused.r1y[k]}, {two.d_dn[k], fused.d_dn[k]}, {two.d_ds[k], fused.d_ds[k]},
                                        {two.d_theta[k], fused.d_theta[k]}, {two.pb_radius[k], fused.pb_radius[k]},
                                        {two.pb_inertia[k], fused.pb_inertia[k]}, {two.pb_kn_area[k], fused.pb_kn_area[k]},
                                        {two.pb_ks_area[k], fused.pb_ks_area[k]},
                                        {two.pb_kn_inertia[k], fused.pb_kn_inertia[k]}})
                        ASSERT_TRUE(same_bits(p, q)) << c0 + k;
                }
            }
        }
    }
}

TEST(PairGeometry, ABlockWithoutBondsGetsTheSameGeometryAndLeavesTheBondsOut) {
    // bonded_slots = false: the contact geometry is the same bits, the bond's is not written
    std::mt19937_64 rng(31);
    Bodies b;
    std::uniform_real_distribution<double> pos(-3e-3, 3e-3), rad(0.5e-3, 1.5e-3), vel(-2.0, 2.0);
    for (int k = 0; k < 200; ++k) {
        b.add(pos(rng), pos(rng), rad(rng), 2650.0);
        b.vx.back() = vel(rng), b.vy.back() = vel(rng), b.omega.back() = 100.0 * vel(rng);
    }
    std::vector<std::uint64_t> keys;
    for (std::uint32_t i = 0; i + 1 < 200; ++i) keys.push_back(pair_key(i, i + 1 + i % 7 > 199 ? 199 : i + 1 + i % 7));
    const std::size_t n = GeometryBlock::capacity;
    for (const bool fused : {false, true}) {
        GeometryBlock with, without;
        for (std::size_t k = 0; k < n; ++k) without.pb_radius[k] = without.pb_kn_area[k] = -1.0;  // sentinels
        if (fused) {
            gather_block_geometry(b, keys.data(), 0, n, false, 0.0, 1e-7, false, bond, true, with);
            gather_block_geometry(b, keys.data(), 0, n, false, 0.0, 1e-7, false, bond, false, without);
        } else {
            gather_block(b, keys.data(), 0, n, false, 0.0, with);
            gather_block(b, keys.data(), 0, n, false, 0.0, without);
            block_geometry(with, n, 1e-7, false, bond, true);
            block_geometry(without, n, 1e-7, false, bond, false);
        }
        for (std::size_t k = 0; k < n; ++k) {
            for (auto [p, q] : {std::pair{with.gap[k], without.gap[k]}, {with.nx[k], without.nx[k]},
                                {with.ny[k], without.ny[k]}, {with.r1x[k], without.r1x[k]}, {with.r1y[k], without.r1y[k]},
                                {with.d_dn[k], without.d_dn[k]}, {with.d_ds[k], without.d_ds[k]},
                                {with.d_theta[k], without.d_theta[k]}, {with.dx[k], without.dx[k]}})
                ASSERT_TRUE(same_bits(p, q)) << k;
            ASSERT_EQ(without.pb_radius[k], -1.0) << k;
            ASSERT_EQ(without.pb_kn_area[k], -1.0) << k;
            ASSERT_GT(with.pb_radius[k], 0.0) << k;
        }
    }
}
