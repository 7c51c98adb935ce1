#pragma once
// Body state as structure of arrays: one contiguous array per quantity, indexed by body id.
// The step loop streams through these; cold data (labels, groups) lives with the scene.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace demcal {

// Fixed degrees of freedom (bit mask): a fixed DOF keeps its velocity (it is prescribed).
enum Dof : std::uint8_t { dof_x = 1, dof_y = 2, dof_rot = 4, dof_all = 7 };

struct Bodies {
    // hot state
    std::vector<double> x, y;          // [m] centre (positions at the full step)
    std::vector<double> vx, vy;        // [m/s] velocity (at the half step)
    std::vector<double> omega;         // [rad/s] angular velocity (at the half step)
    std::vector<double> fx, fy;        // [N] resultant of contact and boundary forces
    std::vector<double> torque;        // [N m]
    std::vector<double> dfx, dfy;      // [N] local-damping force from the damping stage
    std::vector<double> dtorque;       // [N m] local-damping moment
    std::vector<double> radius;        // [m]
    std::vector<double> inv_mass;      // [1/kg] (0 for a body of infinite mass)
    std::vector<double> inv_inertia;   // [1/(kg m^2)]
    // warm state
    std::vector<double> mass;          // [kg] (m = rho pi R^2 t, t = 1 m)
    std::vector<double> inertia;       // [kg m^2] (I = m R^2 / 2)
    std::vector<double> local_damping; // [-] alpha
    std::vector<std::uint8_t> fixed;   // Dof mask
    std::vector<double> x_ref, y_ref;  // [m] positions at the last neighbour-list build
    std::vector<double> e_local;       // [J] energy taken by local damping (cumulative)

    std::size_t size() const { return x.size(); }

    // Calls f(vector&) on every per-body array, in one fixed order. The single list of the
    // arrays: add, reserve, World::memory_bytes and the specimen serializer all go through it, so
    // a new array is grown, counted and saved by adding it here.
    template <class F>
    void for_each_array(F&& f) {
        for (auto* v : {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &dfx, &dfy, &dtorque, &radius,
                        &inv_mass, &inv_inertia, &mass, &inertia, &local_damping, &x_ref, &y_ref,
                        &e_local})
            f(*v);
        f(fixed);
    }
    template <class F>
    void for_each_array(F&& f) const {
        const_cast<Bodies*>(this)->for_each_array([&](const auto& v) { f(v); });
    }

    // Appends a disk of grain density rho [kg/m^3] at rest, free, undamped; returns its id.
    std::uint32_t add(double x0, double y0, double r, double rho) {
        const double pi = 3.14159265358979323846;
        const double m = rho * pi * r * r;
        for_each_array([](auto& v) { v.emplace_back(); });  // zero everywhere, then the non-zeros
        const std::size_t i = x.size() - 1;
        x[i] = x_ref[i] = x0;
        y[i] = y_ref[i] = y0;
        radius[i] = r;
        mass[i] = m;
        inertia[i] = 0.5 * m * r * r;
        inv_mass[i] = 1.0 / m;
        inv_inertia[i] = 1.0 / inertia[i];
        return static_cast<std::uint32_t>(i);
    }

    // Changes a disk's radius keeping its density (used by genesis when it grows floaters).
    void set_radius(std::uint32_t i, double r) {
        const double rho = mass[i] / (3.14159265358979323846 * radius[i] * radius[i]);
        radius[i] = r;
        mass[i] = rho * 3.14159265358979323846 * r * r;
        inertia[i] = 0.5 * mass[i] * r * r;
        inv_mass[i] = 1.0 / mass[i];
        inv_inertia[i] = 1.0 / inertia[i];
    }

    void reserve(std::size_t n) {
        for_each_array([n](auto& v) { v.reserve(n); });
    }
};

}  // namespace demcal
