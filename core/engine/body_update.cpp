#include "core/engine/body_update.h"

#include "core/engine/min_image.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace demcal {

namespace {

// Bodies per chunk: the widened flags (3 x 8 B each) stay in L1.
constexpr std::size_t chunk = 256;

// 1 for a free degree of freedom, 0 for a fixed one, per body of the chunk.
struct FreeFlags {
    double x[chunk], y[chunk], rot[chunk];
};

void widen(const std::uint8_t* fixed, std::size_t i0, std::size_t m, FreeFlags& f) {
    for (std::size_t k = 0; k < m; ++k) {
        const unsigned v = fixed[i0 + k];
        f.x[k] = (v & dof_x) ? 0.0 : 1.0;
        f.y[k] = (v & dof_y) ? 0.0 : 1.0;
        f.rot[k] = (v & dof_rot) ? 0.0 : 1.0;
    }
}

// The x axis of a periodic world: positions wrap into [lo, lo + period).
struct PeriodicX {
    double lo = 0.0, period = 0.0;
};

// Undamped: the damping terms are known to be +0 and are not loaded (verlet_bodies says why).
// Periodic: positions wrap and the displacement along x is the minimum image, each as the scalar
// loop it replaced did (World::integrate, min_image.h), lane by lane. Always inlined, so that
// each of the target clones of verlet_bodies and verlet_bodies_periodic vectorises it for its ISA.
template <bool Undamped, bool Periodic>
[[gnu::always_inline]] inline double verlet_range(Bodies& b, std::size_t i0, std::size_t i1, double dt,
                                                  PeriodicX px) {
    double* __restrict vx = b.vx.data();
    double* __restrict vy = b.vy.data();
    double* __restrict omega = b.omega.data();
    double* __restrict x = b.x.data();
    double* __restrict y = b.y.data();
    double* __restrict fx = b.fx.data();
    double* __restrict fy = b.fy.data();
    double* __restrict tq = b.torque.data();
    const double* __restrict dfx = b.dfx.data();
    const double* __restrict dfy = b.dfy.data();
    const double* __restrict dtq = b.dtorque.data();
    const double* __restrict inv_mass = b.inv_mass.data();
    const double* __restrict inv_inertia = b.inv_inertia.data();
    const double* __restrict x_ref = b.x_ref.data();
    const double* __restrict y_ref = b.y_ref.data();
    const double lo = px.lo, period = px.period;
    FreeFlags free;
    double max_d2 = 0.0;
    for (std::size_t c0 = i0; c0 < i1; c0 += chunk) {
        const std::size_t m = std::min(chunk, i1 - c0);
        widen(b.fixed.data(), c0, m, free);
#pragma omp simd reduction(max : max_d2)
        for (std::size_t k = 0; k < m; ++k) {
            const std::size_t i = c0 + k;
            const double ux = vx[i] + dt * (fx[i] + (Undamped ? 0.0 : dfx[i])) * inv_mass[i];
            const double uy = vy[i] + dt * (fy[i] + (Undamped ? 0.0 : dfy[i])) * inv_mass[i];
            const double uw = omega[i] + dt * (tq[i] + (Undamped ? 0.0 : dtq[i])) * inv_inertia[i];
            fx[i] = 0.0;  // the next force stage's sums start here (World::prepare_force_stage)
            fy[i] = 0.0;
            tq[i] = 0.0;
            const double nvx = free.x[k] != 0.0 ? ux : vx[i];
            const double nvy = free.y[k] != 0.0 ? uy : vy[i];
            const double nw = free.rot[k] != 0.0 ? uw : omega[i];
            vx[i] = nvx;
            vy[i] = nvy;
            omega[i] = nw;
            double nx = x[i] + dt * nvx;
            const double ny = y[i] + dt * nvy;
            double ddx = 0.0;
            if constexpr (Periodic) {
                const bool outside = (nx < lo) | (nx >= lo + period);
                nx = outside ? nx - period * std::floor((nx - lo) / period) : nx;
                ddx = min_image_select(nx - x_ref[i], period);
            } else {
                ddx = nx - x_ref[i];
            }
            x[i] = nx;
            y[i] = ny;
            const double ddy = ny - y_ref[i];
            max_d2 = std::max(max_d2, ddx * ddx + ddy * ddy);
        }
    }
    return max_d2;
}

}  // namespace

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#endif
double verlet_bodies_periodic(Bodies& b, std::size_t i0, std::size_t i1, double dt, double lo, double period,
                              bool undamped) {
    const PeriodicX px{lo, period};
    return undamped ? verlet_range<true, true>(b, i0, i1, dt, px) : verlet_range<false, true>(b, i0, i1, dt, px);
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#endif
double verlet_bodies(Bodies& b, std::size_t i0, std::size_t i1, double dt, bool undamped) {
    return undamped ? verlet_range<true, false>(b, i0, i1, dt, {}) : verlet_range<false, false>(b, i0, i1, dt, {});
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#endif
void damp_bodies(Bodies& b, std::size_t i0, std::size_t i1, double dt) {
    const double* __restrict vx = b.vx.data();
    const double* __restrict vy = b.vy.data();
    const double* __restrict omega = b.omega.data();
    const double* __restrict fx = b.fx.data();
    const double* __restrict fy = b.fy.data();
    const double* __restrict tq = b.torque.data();
    const double* __restrict inv_mass = b.inv_mass.data();
    const double* __restrict inv_inertia = b.inv_inertia.data();
    const double* __restrict alpha_of = b.local_damping.data();
    double* __restrict dfx = b.dfx.data();
    double* __restrict dfy = b.dfy.data();
    double* __restrict dtq = b.dtorque.data();
    double* __restrict e_local = b.e_local.data();
    const double h = 0.5 * dt;
    FreeFlags free;
    for (std::size_t c0 = i0; c0 < i1; c0 += chunk) {
        const std::size_t m = std::min(chunk, i1 - c0);
        widen(b.fixed.data(), c0, m, free);
#pragma omp simd
        for (std::size_t k = 0; k < m; ++k) {
            const std::size_t i = c0 + k;
            const double alpha = alpha_of[i];
            // -alpha |F| sign(v), and 0 where v = 0; copysign rather than a branch on the sign of
            // v (the predictor missed it half the time): the same bits, zeros' signs included.
            auto damp = [alpha](double f, double v) {
                const double mag = std::copysign(alpha * std::abs(f), -v);
                return v == 0.0 ? 0.0 : mag;
            };
            // An undamped body (alpha = 0) gets zero damping and keeps its energy term (e - 0.0
            // is e, bit for bit). Written as selects of the stored values (`on ? ax : 0.0`,
            // `on ? e : e_local[i]`), GCC made them masked stores reloaded at once: a
            // store-forwarding stall that was half of this loop's time in the paper UCS.
            const bool on = alpha != 0.0;
            const double ax = (free.x[k] != 0.0) & on ? damp(fx[i], vx[i]) : 0.0;
            const double ay = (free.y[k] != 0.0) & on ? damp(fy[i], vy[i]) : 0.0;
            const double at = (free.rot[k] != 0.0) & on ? damp(tq[i], omega[i]) : 0.0;
            // The damping force works over the centred step dt v^n (v^n the synchronised
            // velocity), as every force does in the leapfrog energy of World::energy().
            const double sx = vx[i] + h * (fx[i] + ax) * inv_mass[i];
            const double sy = vy[i] + h * (fy[i] + ay) * inv_mass[i];
            const double sw = omega[i] + h * (tq[i] + at) * inv_inertia[i];
            const double work = (ax * sx + ay * sy + at * sw) * dt;
            dfx[i] = ax;
            dfy[i] = ay;
            dtq[i] = at;
            e_local[i] = e_local[i] - (on ? work : 0.0);
        }
    }
}

}  // namespace demcal
