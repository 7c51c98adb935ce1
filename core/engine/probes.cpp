#include "core/engine/probes.h"

#include <limits>

#include "core/engine/min_image.h"

namespace demcal {

std::vector<std::uint32_t> bodies_in_circle(const World& world, Vec2 center, double radius) {
    std::vector<std::uint32_t> out;
    const Bodies& b = world.bodies();
    const auto& periodic = world.settings().periodic_x;
    for (std::uint32_t i = 0; i < b.size(); ++i) {
        double dx = b.x[i] - center.x;
        if (periodic) {
            const double period = periodic->second - periodic->first;
            dx = min_image(dx, period);
        }
        const double dy = b.y[i] - center.y;
        if (dx * dx + dy * dy <= radius * radius) out.push_back(i);
    }
    return out;
}

std::uint32_t nearest_body(const World& world, Vec2 p) {
    const Bodies& b = world.bodies();
    std::uint32_t best = 0;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (std::uint32_t i = 0; i < b.size(); ++i) {
        const double d2 = (b.x[i] - p.x) * (b.x[i] - p.x) + (b.y[i] - p.y) * (b.y[i] - p.y);
        if (d2 < best_d2) {
            best_d2 = d2;
            best = i;
        }
    }
    return best;
}

Vec2 mean_velocity(const World& world, const std::vector<std::uint32_t>& bodies) {
    if (bodies.empty()) return {};
    Vec2 sum;
    for (auto i : bodies) sum += world.synced_velocity(i);
    return sum * (1.0 / static_cast<double>(bodies.size()));
}

void Recorder::add(std::string name, Probe probe) {
    series_.push_back({std::move(name), {}});
    probes_.push_back(std::move(probe));
}

void Recorder::add_time_and_energy() {
    add("time_s", [](const World& w) { return w.time(); });
    energy_first_ = series_.size();
    for (const char* name : {"energy.kinetic_j", "energy.strain_linear_j", "energy.strain_bond_j",
                             "energy.dashpot_j", "energy.slip_j", "energy.local_damping_j",
                             "energy.bond_break_j", "energy.absorbed_j", "energy.boundary_work_j",
                             "energy.balance_j"})
        series_.push_back({name, {}});
    with_energy_ = true;
}

void Recorder::maybe_sample(const World& world, bool force) {
    const std::uint64_t s = world.step_count();
    if (s == last_step_) return;
    if (!force && s % static_cast<std::uint64_t>(interval_) != 0) return;
    last_step_ = s;
    std::size_t p = 0;
    for (std::size_t k = 0; k < series_.size(); ++k) {
        if (with_energy_ && k == energy_first_) {
            const EnergyLedger e = world.energy();  // once per sample
            for (double v : {e.kinetic, e.strain_linear, e.strain_bond, e.dashpot, e.slip,
                             e.local_damping, e.bond_break, e.absorbed, e.boundary_work, e.balance()})
                series_[k++].values.push_back(v);
            --k;
            continue;
        }
        series_[k].values.push_back(probes_[p++](world));
    }
}

}  // namespace demcal
