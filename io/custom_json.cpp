#include "io/custom_json.h"

#include "core/error.h"
#include "io/json_reader.h"
#include "io/model_json.h"

namespace demcal::io {

using nlohmann::json;

Vec2 vec2_from_json(const json& v, const std::string& pointer) {
    if (!v.is_array() || v.size() != 2) throw InputError(pointer, "must be an array [x, y]");
    return {as_number(v[0], pointer + "/0"), as_number(v[1], pointer + "/1")};
}

namespace {

std::uint8_t read_fix(const json* v, const std::string& pointer) {
    if (!v) return 0;
    if (!v->is_array()) throw InputError(pointer, "must be an array of \"x\", \"y\", \"rotation\"");
    std::uint8_t mask = 0;
    for (std::size_t k = 0; k < v->size(); ++k) {
        const json& e = (*v)[k];
        const std::string s = e.is_string() ? e.get<std::string>() : "";
        if (s == "x") mask |= dof_x;
        else if (s == "y") mask |= dof_y;
        else if (s == "rotation") mask |= dof_rot;
        else throw InputError(pointer + "/" + std::to_string(k), "must be \"x\", \"y\" or \"rotation\"");
    }
    return mask;
}

std::uint32_t index_from(const json& v, const std::string& pointer) {
    const double d = as_number(v, pointer);
    if (d < 0 || d != std::floor(d) || d > 4e9) throw InputError(pointer, "must be a disk index");
    return static_cast<std::uint32_t>(d);
}

}  // namespace

CustomDef custom_def_from_json(const json& params) {
    CustomDef d;
    ObjectReader r(params, "");
    d.seed = static_cast<std::uint64_t>(r.integer("seed", 1, 0, std::int64_t{1} << 53));
    const std::string fidelity = r.string("fidelity", "standard");
    if (fidelity != "fast" && fidelity != "standard" && fidelity != "paper")
        throw InputError("/fidelity", "must be \"fast\", \"standard\" or \"paper\"");
    const std::string model = r.string("model", "linear");
    if (model == "linear") d.model.kind = ContactModelKind::linear;
    else if (model == "linearpbond") d.model.kind = ContactModelKind::linearpbond;
    else throw InputError("/model", "must be \"linear\" or \"linearpbond\" (got \"" + model + "\")");
    if (const json* c = r.get("contact")) {
        ObjectReader cr(*c, "/contact");
        read_model_params(cr, d.model);
        cr.finish();
    }

    const json* disks = r.get("disks");
    if (!disks || !disks->is_array()) throw InputError("/disks", "must be an array of disks");
    d.disks.reserve(disks->size());
    for (std::size_t i = 0; i < disks->size(); ++i) {
        ObjectReader dr((*disks)[i], "/disks/" + std::to_string(i));
        DiskDef k;
        k.x = dr.number("x", 0.0);
        k.y = dr.number("y", 0.0);
        if (!dr.has("radius")) throw InputError(dr.pointer("radius"), "is required");
        k.radius = dr.number("radius", 0.0);
        k.density = dr.number("density", k.density);
        k.vx = dr.number("vx", 0.0);
        k.vy = dr.number("vy", 0.0);
        k.spin = dr.number("spin", 0.0);
        k.fixed = read_fix(dr.get("fix"), dr.pointer("fix"));
        k.local_damping = dr.number("local_damping", 0.0);
        dr.finish();
        d.disks.push_back(k);
    }
    if (const json* walls = r.get("walls")) {
        if (!walls->is_array()) throw InputError("/walls", "must be an array of walls");
        for (std::size_t w = 0; w < walls->size(); ++w) {
            const std::string p = "/walls/" + std::to_string(w);
            ObjectReader wr((*walls)[w], p);
            WallDef k;
            const json* p0 = wr.get("p0");
            const json* p1 = wr.get("p1");
            if (!p0 || !p1) throw InputError(p, "needs p0 and p1");
            k.p0 = vec2_from_json(*p0, p + "/p0");
            k.p1 = vec2_from_json(*p1, p + "/p1");
            if (const json* v = wr.get("velocity")) k.velocity = vec2_from_json(*v, p + "/velocity");
            read_wall_material(wr, k.material);
            wr.finish();
            d.walls.push_back(k);
        }
    }
    if (const json* b = r.get("bonds")) {
        if (b->is_string() && b->get<std::string>() == "none") {
            d.bonds = BondMode::none;
        } else if (b->is_string() && b->get<std::string>() == "touching") {
            d.bonds = BondMode::touching;
        } else if (b->is_array()) {
            d.bonds = BondMode::pairs;
            for (std::size_t k = 0; k < b->size(); ++k) {
                const std::string p = "/bonds/" + std::to_string(k);
                const json& e = (*b)[k];
                if (!e.is_array() || e.size() != 2) throw InputError(p, "must be a pair [i, j]");
                d.bond_pairs.emplace_back(index_from(e[0], p + "/0"), index_from(e[1], p + "/1"));
            }
        } else {
            throw InputError("/bonds", "must be \"none\", \"touching\" or a list of pairs [[i, j], ...]");
        }
    }
    d.bond_gap = r.number("bond_gap", 0.0);
    if (const json* px = r.get("periodic_x"); px && !px->is_null()) {
        const Vec2 v = vec2_from_json(*px, "/periodic_x");
        d.periodic_x = std::make_pair(v.x, v.y);
    }
    d.steps = static_cast<std::uint64_t>(r.integer("steps", 0, 0, 100'000'000));
    d.duration = r.number("duration", 0.0);
    d.timestep = r.optional_number("timestep");
    d.timestep_safety = r.number("timestep_safety", d.timestep_safety);
    if (const json* rec = r.get("record")) {
        ObjectReader rr(*rec, "/record");
        d.record.interval = static_cast<int>(rr.integer("interval", d.record.interval, 1, 1'000'000'000));
        d.record.energy = rr.boolean("energy", d.record.energy);
        d.record.walls = rr.boolean("walls", d.record.walls);
        d.record.final_state = rr.boolean("final_state", d.record.final_state);
        if (const json* ps = rr.get("particles")) {
            if (!ps->is_array()) throw InputError("/record/particles", "must be an array of disk indices");
            for (std::size_t k = 0; k < ps->size(); ++k)
                d.record.particles.push_back(index_from((*ps)[k], "/record/particles/" + std::to_string(k)));
        }
        if (const json* gs = rr.get("gauges")) {
            if (!gs->is_array()) throw InputError("/record/gauges", "must be an array of {x, y, radius}");
            for (std::size_t k = 0; k < gs->size(); ++k) {
                ObjectReader gr((*gs)[k], "/record/gauges/" + std::to_string(k));
                GaugeDef g;
                g.center = {gr.number("x", 0.0), gr.number("y", 0.0)};
                g.radius = gr.number("radius", 0.0);
                gr.finish();
                d.record.gauges.push_back(g);
            }
        }
        rr.finish();
    }
    r.finish();
    validate(d);
    return d;
}

json custom_def_to_json(const CustomDef& d) {
    json o;
    o["seed"] = d.seed;
    o["model"] = d.model.kind == ContactModelKind::linear ? "linear" : "linearpbond";
    json c = json::object();
    write_model_params(d.model, c);
    o["contact"] = c;
    o["disk_count"] = d.disks.size();
    o["wall_count"] = d.walls.size();
    o["bonds"] = d.bonds == BondMode::none ? json("none")
                 : d.bonds == BondMode::touching ? json("touching")
                                                 : json(d.bond_pairs.size());
    o["bond_gap"] = d.bond_gap;
    o["periodic_x"] = d.periodic_x ? json::array({d.periodic_x->first, d.periodic_x->second}) : json();
    o["steps"] = d.steps;
    o["duration"] = d.duration;
    o["timestep"] = d.timestep ? json(*d.timestep) : json();
    o["timestep_safety"] = d.timestep_safety;
    o["record"] = {{"interval", d.record.interval}, {"energy", d.record.energy},
                   {"particles", d.record.particles}, {"gauges", d.record.gauges.size()},
                   {"walls", d.record.walls}, {"final_state", d.record.final_state}};
    return o;
}

json ledger_to_json(const EnergyLedger& e) {
    return {{"kinetic_j", e.kinetic},           {"strain_linear_j", e.strain_linear},
            {"strain_bond_j", e.strain_bond},   {"dashpot_j", e.dashpot},
            {"slip_j", e.slip},                 {"local_damping_j", e.local_damping},
            {"bond_break_j", e.bond_break},     {"absorbed_j", e.absorbed},
            {"boundary_work_j", e.boundary_work}, {"balance_j", e.balance()}};
}

json history_to_json(const std::vector<Series>& history) {
    json h = json::object();
    for (const auto& s : history) h[s.name] = s.values;
    return h;
}

json custom_result_to_json(const CustomResult& r) {
    json o;
    o["scene"] = "custom";
    o["steps"] = r.steps;
    o["time_s"] = r.time_s;
    o["timestep_s"] = r.timestep_s;
    o["critical_timestep_s"] = r.critical_timestep_s;
    o["energy"] = ledger_to_json(r.energy);
    o["bonds"] = {{"intact", r.bonds.intact}, {"broken_tension", r.bonds.broken_tension},
                  {"broken_shear", r.bonds.broken_shear}};
    o["contacts_touching"] = r.contacts;
    o["history"] = history_to_json(r.history);
    if (!r.final_disks.empty()) {
        json disks = json::array();
        for (const auto& k : r.final_disks)
            disks.push_back({{"x", k.x}, {"y", k.y}, {"vx", k.vx}, {"vy", k.vy}, {"omega", k.omega}});
        o["final_disks"] = disks;
    }
    o["warnings"] = r.warnings;
    return o;
}

}  // namespace demcal::io
