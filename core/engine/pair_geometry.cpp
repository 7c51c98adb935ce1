#include "core/engine/pair_geometry.h"

#include <cmath>

#include "core/engine/min_image.h"

namespace demcal {

// Compiled with -fno-math-errno -fno-trapping-math (core/CMakeLists.txt, this file only): the
// square roots are then the instruction, not a call that may set errno, and the divisions may be
// done in every lane before the select. Both flags concern errno and FP exception traps, not
// values: the bits are those of the scalar code (tests/core/test_pair_geometry.cpp). And with
// -ffp-contract=off: the x86-64-v4 build has FMA, which would round a * b + c once.
namespace {

// One slot's outputs from its inputs: every line is the scalar formula it replaced, operand for
// operand (same rounding). Inlined into each loop below, in each of their builds. Bonds: the
// block has a bonded slot, so the bond's geometry is filled too. UnitKratio: the bond's
// pb_kratio is 1 (the paper's), and its shear stiffness is the normal one without the division
// (x / 1.0 is x: the same bits; one of the slot's five divisions and two square roots).
template <bool Bonds, bool UnitKratio = false>
[[gnu::always_inline]] inline void geometry_lane(GeometryBlock& g, std::size_t k, double dx, double dy, double ri,
                                                 double rj, double vxi, double vyi, double vxj, double vyj,
                                                 double wi, double wj, double dt, const BondStiffness& bond) {
    const double dist = std::sqrt(dx * dx + dy * dy);
    const double gap = dist - ri - rj;
    // Coincident centres (dist = 0) take n = (1, 0): a select of the quotients, which are
    // computed in every lane (allowed by -fno-trapping-math; a 0/0 lane is discarded).
    const double qx = dx / dist, qy = dy / dist;
    const double nx = dist > 0.0 ? qx : 1.0;
    const double ny = dist > 0.0 ? qy : 0.0;
    const double tx = -ny, ty = nx;
    const double s = ri + 0.5 * gap;
    const double r1x = nx * s, r1y = ny * s;    // x_c - x_i
    const double r2x = r1x - dx, r2y = r1y - dy;  // x_c - x_j
    const double v1x = vxi - wi * r1y, v1y = vyi + wi * r1x;
    const double v2x = vxj - wj * r2y, v2y = vyj + wj * r2x;
    const double vrx = v2x - v1x, vry = v2y - v1y;
    // Exact change of the centre distance over the step: the centres moved by dt v, so
    // |d_old|^2 = |d|^2 - 2 dt d.dv + dt^2 |dv|^2; written without cancellation.
    const double ddx = dt * (vxj - vxi), ddy = dt * (vyj - vyi);
    const double ox = dx - ddx, oy = dy - ddy;
    const double dist_old = std::sqrt(ox * ox + oy * oy);
    const double d_dn = (ddx * ddx + ddy * ddy - 2.0 * (dx * ddx + dy * ddy)) / (dist_old + dist);
    const double d_ds = (vrx * tx + vry * ty) * dt;
    const double d_theta = (wj - wi) * dt;
    g.gap[k] = gap;
    g.nx[k] = nx;
    g.ny[k] = ny;
    g.r1x[k] = r1x;
    g.r1y[k] = r1y;
    g.d_dn[k] = d_dn;
    g.d_ds[k] = d_ds;
    g.d_theta[k] = d_theta;
    if constexpr (!Bonds) return;
    const BondGeometry pb = bond_geometry<UnitKratio>(bond.pb_rmul, bond.pb_emod, bond.pb_kratio, ri, rj);
    g.pb_radius[k] = pb.radius;
    g.pb_inertia[k] = pb.inertia;
    g.pb_kn_area[k] = pb.kn_area;
    g.pb_ks_area[k] = pb.ks_area;
    g.pb_kn_inertia[k] = pb.kn_inertia;
}

// The loops of block_geometry and gather_block_geometry, with or without the bond's geometry;
// inlined into each build of their callers, so that they are vectorised for its ISA.
template <bool Bonds, bool UnitKratio = false>
[[gnu::always_inline]] inline void geometry_lanes(GeometryBlock& g, std::size_t n, double dt, const BondStiffness& bond) {
#pragma omp simd
    for (std::size_t k = 0; k < n; ++k)
        geometry_lane<Bonds, UnitKratio>(g, k, g.dx[k], g.dy[k], g.ri[k], g.rj[k], g.vxi[k], g.vyi[k], g.vxj[k],
                                         g.vyj[k], g.wi[k], g.wj[k], dt, bond);
}

// Periodic: dx is the minimum image (min_image_select: gather_block's min_image as selects).
template <bool Periodic, bool Bonds, bool UnitKratio = false>
[[gnu::always_inline]] inline void gather_geometry_lanes(const Bodies& b, const std::uint64_t* key, std::size_t n,
                                                         double period, double dt, const BondStiffness& bond,
                                                         GeometryBlock& g) {
    const double *x = b.x.data(), *y = b.y.data(), *r = b.radius.data();
    const double *vx = b.vx.data(), *vy = b.vy.data(), *w = b.omega.data();
#pragma omp simd
    for (std::size_t k = 0; k < n; ++k) {
        const std::uint64_t i = key[k] >> 32, j = key[k] & 0xffffffffu;  // key_first, key_second
        const double dx = Periodic ? min_image_select(x[j] - x[i], period) : x[j] - x[i];
        const double dy = y[j] - y[i];
        g.dx[k] = dx;
        g.dy[k] = dy;
        geometry_lane<Bonds, UnitKratio>(g, k, dx, dy, r[i], r[j], vx[i], vy[i], vx[j], vy[j], w[i], w[j], dt, bond);
    }
}

}  // namespace

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#endif
void block_geometry(GeometryBlock& g, std::size_t n, double dt, bool at_rest, const BondStiffness& bond,
                    bool bonded_slots) {
    if (bonded_slots && bond.pb_kratio == 1.0)
        geometry_lanes<true, true>(g, n, dt, bond);
    else if (bonded_slots)
        geometry_lanes<true>(g, n, dt, bond);
    else
        geometry_lanes<false>(g, n, dt, bond);
    if (at_rest) {
        for (std::size_t k = 0; k < n; ++k) g.d_dn[k] = g.d_ds[k] = g.d_theta[k] = 0.0;
    }
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#endif
void gather_block_geometry(const Bodies& b, const std::uint64_t* keys, std::size_t c0, std::size_t n, bool periodic,
                           double period, double dt, bool at_rest, const BondStiffness& bond, bool bonded_slots,
                           GeometryBlock& g) {
    // Written out, not through a generic lambda: a lambda is a function of its own, not one of
    // this function's target clones, and the lanes inlined into it were built for the baseline
    // ISA (a lambda here took the standard wave strip from 4.5 to 7.4 s).
    const std::uint64_t* key = keys + c0;
    const bool unit = bond.pb_kratio == 1.0;
    if (periodic) {
        if (bonded_slots && unit)
            gather_geometry_lanes<true, true, true>(b, key, n, period, dt, bond, g);
        else if (bonded_slots)
            gather_geometry_lanes<true, true>(b, key, n, period, dt, bond, g);
        else
            gather_geometry_lanes<true, false>(b, key, n, period, dt, bond, g);
    } else {
        if (bonded_slots && unit)
            gather_geometry_lanes<false, true, true>(b, key, n, period, dt, bond, g);
        else if (bonded_slots)
            gather_geometry_lanes<false, true>(b, key, n, period, dt, bond, g);
        else
            gather_geometry_lanes<false, false>(b, key, n, period, dt, bond, g);
    }
    if (at_rest) {
        for (std::size_t k = 0; k < n; ++k) g.d_dn[k] = g.d_ds[k] = g.d_theta[k] = 0.0;
    }
}

}  // namespace demcal
