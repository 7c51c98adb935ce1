#include "core/engine/pair_geometry.h"

#include <cmath>

namespace demcal {

// Compiled with -fno-math-errno -fno-trapping-math (core/CMakeLists.txt, this file only): the
// square roots are then the instruction, not a call that may set errno, and the divisions may be
// done in every lane before the select. Both flags concern errno and FP exception traps, not
// values: the bits are those of the scalar code (tests/core/test_pair_geometry.cpp). And with
// -ffp-contract=off: the x86-64-v4 build has FMA, which would round a * b + c once.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#endif
void block_geometry(GeometryBlock& g, std::size_t n, double dt, bool at_rest, const BondStiffness& bond) {
    // Every line is the scalar formula it replaced, operand for operand (same rounding).
#pragma omp simd
    for (std::size_t k = 0; k < n; ++k) {
        const double dx = g.dx[k], dy = g.dy[k];
        const double dist = std::sqrt(dx * dx + dy * dy);
        const double gap = dist - g.ri[k] - g.rj[k];
        // Coincident centres (dist = 0) take n = (1, 0): a select of the quotients, which are
        // computed in every lane (allowed by -fno-trapping-math; a 0/0 lane is discarded).
        const double qx = dx / dist, qy = dy / dist;
        const double nx = dist > 0.0 ? qx : 1.0;
        const double ny = dist > 0.0 ? qy : 0.0;
        const double tx = -ny, ty = nx;
        const double s = g.ri[k] + 0.5 * gap;
        const double r1x = nx * s, r1y = ny * s;    // x_c - x_i
        const double r2x = r1x - dx, r2y = r1y - dy;  // x_c - x_j
        const double v1x = g.vxi[k] - g.wi[k] * r1y, v1y = g.vyi[k] + g.wi[k] * r1x;
        const double v2x = g.vxj[k] - g.wj[k] * r2y, v2y = g.vyj[k] + g.wj[k] * r2x;
        const double vrx = v2x - v1x, vry = v2y - v1y;
        // Exact change of the centre distance over the step: the centres moved by dt v, so
        // |d_old|^2 = |d|^2 - 2 dt d.dv + dt^2 |dv|^2; written without cancellation.
        const double ddx = dt * (g.vxj[k] - g.vxi[k]), ddy = dt * (g.vyj[k] - g.vyi[k]);
        const double ox = dx - ddx, oy = dy - ddy;
        const double dist_old = std::sqrt(ox * ox + oy * oy);
        const double d_dn = (ddx * ddx + ddy * ddy - 2.0 * (dx * ddx + dy * ddy)) / (dist_old + dist);
        const double d_ds = (vrx * tx + vry * ty) * dt;
        const double d_theta = (g.wj[k] - g.wi[k]) * dt;
        g.gap[k] = gap;
        g.nx[k] = nx;
        g.ny[k] = ny;
        g.r1x[k] = r1x;
        g.r1y[k] = r1y;
        g.d_dn[k] = d_dn;
        g.d_ds[k] = d_ds;
        g.d_theta[k] = d_theta;
        const BondGeometry pb = bond_geometry(bond.pb_rmul, bond.pb_emod, bond.pb_kratio, g.ri[k], g.rj[k]);
        g.pb_radius[k] = pb.radius;
        g.pb_inertia[k] = pb.inertia;
        g.pb_kn_area[k] = pb.kn_area;
        g.pb_ks_area[k] = pb.ks_area;
        g.pb_kn_inertia[k] = pb.kn_inertia;
    }
    if (at_rest) {
        for (std::size_t k = 0; k < n; ++k) g.d_dn[k] = g.d_ds[k] = g.d_theta[k] = 0.0;
    }
}

}  // namespace demcal
