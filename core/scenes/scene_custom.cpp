#include "core/scenes/scene_custom.h"

#include <cmath>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/validation.h"

namespace demcal {

using check::finite;
using check::non_negative;
using check::num;
using check::positive;
using check::require;

void validate(const CustomDef& d) {
    validate_model(d.model, "/contact");
    require(!d.disks.empty(), "/disks", "must list at least one disk", 0);
    for (std::size_t i = 0; i < d.disks.size(); ++i) {
        const std::string p = "/disks/" + std::to_string(i);
        const DiskDef& k = d.disks[i];
        finite(k.x, p + "/x");
        finite(k.y, p + "/y");
        positive(k.radius, p + "/radius");
        positive(k.density, p + "/density");
        finite(k.vx, p + "/vx");
        finite(k.vy, p + "/vy");
        finite(k.spin, p + "/spin");
        non_negative(k.local_damping, p + "/local_damping");
        require(k.local_damping < 1.0, p + "/local_damping", "must be in [0, 1)", k.local_damping);
        if (d.periodic_x)
            require(k.x >= d.periodic_x->first && k.x < d.periodic_x->second, p + "/x",
                    "must lie inside the periodic range", k.x);
    }
    for (std::size_t w = 0; w < d.walls.size(); ++w) {
        const std::string p = "/walls/" + std::to_string(w);
        const WallDef& k = d.walls[w];
        for (double v : {k.p0.x, k.p0.y, k.p1.x, k.p1.y, k.velocity.x, k.velocity.y}) finite(v, p);
        require((k.p1 - k.p0).norm() > 0.0, p + "/p1", "wall must have a non-zero length", 0);
        positive(k.material.emod, p + "/emod");
        positive(k.material.kratio, p + "/kratio");
        non_negative(k.material.fric, p + "/fric");
        non_negative(k.material.dp_nratio, p + "/dp_nratio");
        non_negative(k.material.dp_sratio, p + "/dp_sratio");
    }
    if (d.bonds != BondMode::none)
        require(d.model.kind == ContactModelKind::linearpbond, "/bonds",
                "bonds need the linearpbond model", 0);
    finite(d.bond_gap, "/bond_gap");
    for (std::size_t k = 0; k < d.bond_pairs.size(); ++k) {
        const auto [i, j] = d.bond_pairs[k];
        const std::string p = "/bonds/" + std::to_string(k);
        require(i < d.disks.size() && j < d.disks.size() && i != j, p,
                "must name two different disks by index", static_cast<double>(std::max(i, j)));
    }
    if (d.periodic_x) {
        finite(d.periodic_x->first, "/periodic_x/0");
        finite(d.periodic_x->second, "/periodic_x/1");
        require(d.periodic_x->second > d.periodic_x->first, "/periodic_x", "needs x_min < x_max", 0);
    }
    require(d.steps > 0 || d.duration > 0.0, "/steps", "give steps > 0 or duration > 0", 0);
    non_negative(d.duration, "/duration");
    require(d.steps <= 100'000'000, "/steps", "must be <= 1e8", static_cast<double>(d.steps));
    if (d.timestep) positive(*d.timestep, "/timestep");
    positive(d.timestep_safety, "/timestep_safety");
    require(d.timestep_safety <= 1.0, "/timestep_safety", "must be in (0, 1]", d.timestep_safety);
    require(d.record.interval >= 1, "/record/interval", "must be >= 1", d.record.interval);
    for (std::size_t k = 0; k < d.record.particles.size(); ++k)
        require(d.record.particles[k] < d.disks.size(), "/record/particles/" + std::to_string(k),
                "is not a disk index", d.record.particles[k]);
    for (std::size_t k = 0; k < d.record.gauges.size(); ++k)
        positive(d.record.gauges[k].radius, "/record/gauges/" + std::to_string(k) + "/radius");
}

World build_world(const CustomDef& d) {
    validate(d);
    WorldSettings s;
    s.model = d.model;
    s.timestep = d.timestep;
    s.timestep_safety = d.timestep_safety;
    s.periodic_x = d.periodic_x;
    World world(s);
    Bodies& b = world.bodies();
    b.reserve(d.disks.size());
    for (const DiskDef& k : d.disks) {
        const auto i = b.add(k.x, k.y, k.radius, k.density);
        b.vx[i] = k.vx;
        b.vy[i] = k.vy;
        b.omega[i] = k.spin;
        b.fixed[i] = k.fixed;
        b.local_damping[i] = k.local_damping;
    }
    for (const WallDef& k : d.walls) {
        Wall w;
        w.p0 = k.p0;
        w.p1 = k.p1;
        w.velocity = k.velocity;
        w.material = k.material;
        world.walls().push_back(w);
    }
    world.refresh();
    if (d.bonds == BondMode::touching) world.install_bonds(d.bond_gap, d.seed);
    for (const auto& [i, j] : d.bond_pairs) world.install_bond(i, j, d.seed);
    return world;
}

CustomResult run_custom(const CustomDef& d, const RunContext& ctx) {
    World world = build_world(d);
    CustomResult r;
    if (d.timestep && *d.timestep > world.critical_timestep())
        r.warnings.push_back("timestep " + num(*d.timestep) + " s is above the damped stability estimate " +
                             num(world.critical_timestep()) + " s");

    Recorder rec(d.record.interval);
    if (d.record.energy) rec.add_time_and_energy();
    else rec.add("time_s", [](const World& w) { return w.time(); });
    for (auto id : d.record.particles) {
        const std::string p = "particle." + std::to_string(id) + ".";
        rec.add(p + "x_m", [id](const World& w) { return w.bodies().x[id]; });
        rec.add(p + "y_m", [id](const World& w) { return w.bodies().y[id]; });
        rec.add(p + "vx_m_s", [id](const World& w) { return w.synced_velocity(id).x; });
        rec.add(p + "vy_m_s", [id](const World& w) { return w.synced_velocity(id).y; });
        rec.add(p + "omega_rad_s", [id](const World& w) { return w.synced_omega(id); });
    }
    for (std::size_t g = 0; g < d.record.gauges.size(); ++g) {
        auto members = bodies_in_circle(world, d.record.gauges[g].center, d.record.gauges[g].radius);
        if (members.empty())
            throw InputError("/record/gauges/" + std::to_string(g), "no disk centre lies inside the gauge circle");
        const std::string p = "gauge." + std::to_string(g) + ".";
        rec.add(p + "vx_m_s", [members](const World& w) { return mean_velocity(w, members).x; });
        rec.add(p + "vy_m_s", [members](const World& w) { return mean_velocity(w, members).y; });
    }
    if (d.record.walls) {
        for (std::size_t k = 0; k < world.walls().size(); ++k) {
            const std::string p = "wall." + std::to_string(k) + ".";
            rec.add(p + "fx_n", [k](const World& w) { return w.walls()[k].force.x; });
            rec.add(p + "fy_n", [k](const World& w) { return w.walls()[k].force.y; });
            rec.add(p + "dx_m", [k](const World& w) { return w.walls()[k].displacement.x; });
            rec.add(p + "dy_m", [k](const World& w) { return w.walls()[k].displacement.y; });
        }
    }

    const std::uint64_t total =
        d.steps > 0 ? d.steps : static_cast<std::uint64_t>(std::ceil(d.duration / world.timestep()));
    rec.maybe_sample(world, true);
    world.set_stage("run");
    const std::uint64_t chunk = 256;
    for (std::uint64_t done = 0; done < total;) {
        if (ctx.cancelled()) throw Cancelled();
        const std::uint64_t n = std::min(chunk, total - done);
        for (std::uint64_t k = 0; k < n; ++k) {
            world.step(ctx);
            rec.maybe_sample(world);
        }
        done += n;
        ctx.report(static_cast<double>(done) / static_cast<double>(total),
                   "step " + std::to_string(done) + " of " + std::to_string(total));
    }
    rec.maybe_sample(world, true);

    r.steps = world.step_count();
    r.time_s = world.time();
    r.timestep_s = world.timestep();
    r.critical_timestep_s = world.critical_timestep();
    r.energy = world.energy();
    r.bonds = world.bond_counts();
    r.contacts = world.contacts_touching();
    r.history = rec.take();
    if (d.record.final_state) {
        const Bodies& b = world.bodies();
        for (std::uint32_t i = 0; i < b.size(); ++i) {
            const Vec2 v = world.synced_velocity(i);
            r.final_disks.push_back({b.x[i], b.y[i], v.x, v.y, world.synced_omega(i)});
        }
    }
    return r;
}

}  // namespace demcal
