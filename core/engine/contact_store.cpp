#include "core/engine/contact_store.h"

#include "core/engine/neighbor_grid.h"

#include <cmath>
#include <numbers>

namespace demcal {

ModelConstants ModelConstants::of(const ContactModelDef& m) {
    ModelConstants c;
    c.fric = m.linear.fric;
    c.dp_nratio = m.linear.dp_nratio;
    c.dp_sratio = m.linear.dp_sratio;
    c.pb_rmul = m.bond.pb_rmul;
    c.pb_emod = m.bond.pb_emod;
    c.pb_kratio = m.bond.pb_kratio;
    // the same expression install_bond uses, so the value is the one a ContactConfig held
    c.pb_tan_fa = std::tan(m.bond.pb_fa * std::numbers::pi / 180.0);
    c.pb_mcf = m.bond.pb_mcf;
    c.dp_mode = static_cast<std::uint8_t>(m.linear.dp_mode);
    c.lin_mode = static_cast<std::uint8_t>(m.linear.lin_mode);
    return c;
}

BondGeometry ContactStore::bond_geometry(std::size_t k, double ri, double rj) const {
    if (hot[k].bond_state != BondState::bonded) return BondGeometry{};
    return demcal::bond_geometry(model.pb_rmul, model.pb_emod, model.pb_kratio, ri, rj);
}

ContactConfig ContactStore::config(std::size_t k, const std::vector<double>& radius) const {
    const ContactHot& h = hot[k];
    ContactConfig c;
    c.kn = h.kn;
    c.ks = h.ks;
    c.cn = h.cn;
    c.cs = h.cs;
    c.fric = model.fric;
    c.dp_mode = model.dp_mode;
    c.lin_mode = model.lin_mode;
    // as mix_ball_ball and install_bond computed them
    c.dt_kn = dashpot_inflated(h.kn, model.dp_nratio);
    c.dt_ks = dashpot_inflated(h.ks, model.dp_sratio);
    if (h.bond != no_bond) {
        const BondRecord& b = bonds[h.bond];
        const BondGeometry g = bond_geometry(k, radius[key_first(key[k])], radius[key_second(key[k])]);
        c.pb_kn_area = g.kn_area;
        c.pb_ks_area = g.ks_area;
        c.pb_kn_inertia = g.kn_inertia;
        c.pb_radius = g.radius;
        c.pb_area = g.area;
        c.pb_inertia = g.inertia;
        c.pb_ten = b.ten;
        c.pb_coh = b.coh;
        c.pb_tan_fa = model.pb_tan_fa;
        c.pb_mcf = model.pb_mcf;
        if (h.bond_state == BondState::bonded) {
            c.dt_kn += g.kn_area;
            c.dt_ks += g.ks_area;
        }
    }
    return c;
}

ContactState ContactStore::state(std::size_t k) const {
    const ContactHot& h = hot[k];
    ContactState s;
    s.fn = h.fn;
    s.fs = h.fs;
    s.fdn = h.fdn;
    s.fds = h.fds;
    if (h.bond != no_bond) {
        s.pb_fn = bonds[h.bond].fn;
        s.pb_fs = bonds[h.bond].fs;
        s.pb_m = bonds[h.bond].m;
        s.e_break = bonds[h.bond].e_break;
    }
    s.e_dashpot = h.e_dashpot;
    s.e_slip = h.e_slip;
    s.bond = h.bond_state;
    s.slipping = h.slipping;
    s.touching = h.touching;
    s.carried = h.carried;
    s.carry_age = h.carry_age;
    return s;
}

void ContactStore::set(std::size_t k, const ContactConfig& cfg, const ContactState& st) {
    ContactHot& h = hot[k];
    h.kn = cfg.kn;
    h.ks = cfg.ks;
    h.cn = cfg.cn;
    h.cs = cfg.cs;
    store_linear_state(h, st);
    h.carried = st.carried;
    h.carry_age = st.carry_age;
    if (st.bond == BondState::none) {
        h.bond = no_bond;
        return;
    }
    if (h.bond == no_bond) {
        h.bond = static_cast<std::uint32_t>(bonds.size());
        bonds.emplace_back();
    }
    bonds[h.bond] = {cfg.pb_ten, cfg.pb_coh, st.pb_fn, st.pb_fs, st.pb_m, st.e_break};
}

void ContactStore::init_entry(std::size_t k, std::uint64_t pair, const ContactConfig& cfg) {
    key[k] = pair;
    hot[k] = ContactHot{};
    hot[k].kn = cfg.kn;
    hot[k].ks = cfg.ks;
    hot[k].cn = cfg.cn;
    hot[k].cs = cfg.cs;
}

PairList ContactStore::to_pair_list(const std::vector<double>& radius) const {
    PairList l;
    l.key = key;
    l.config.reserve(size());
    l.state.reserve(size());
    for (std::size_t k = 0; k < size(); ++k) {
        l.config.push_back(config(k, radius));
        l.state.push_back(state(k));
    }
    return l;
}

void ContactStore::assign(const PairList& list) {
    clear();
    key = list.key;
    resize(list.size());
    std::size_t n_bonds = 0;
    for (const ContactState& st : list.state) n_bonds += st.bond != BondState::none ? 1 : 0;
    bonds.reserve(n_bonds);
    for (std::size_t k = 0; k < list.size(); ++k) set(k, list.config[k], list.state[k]);
}

void ContactStore::repack_bonds() {
    bool in_order = true;
    std::uint32_t next = 0;
    for (const ContactHot& h : hot) {
        if (h.bond == no_bond) continue;
        if (h.bond < next) {
            in_order = false;
            break;
        }
        next = h.bond + 1;
    }
    std::uint32_t w = 0;
    if (in_order) {
        // the write index never passes the read index
        for (ContactHot& h : hot) {
            if (h.bond == no_bond) continue;
            if (h.bond != w) bonds[w] = bonds[h.bond];
            h.bond = w++;
        }
        bonds.resize(w);
        return;
    }
    std::vector<BondRecord> packed;
    packed.reserve(bonds.size());
    for (ContactHot& h : hot) {
        if (h.bond == no_bond) continue;
        packed.push_back(bonds[h.bond]);
        h.bond = w++;
    }
    bonds.swap(packed);
}

std::size_t ContactStore::memory_bytes() const {
    return key.capacity() * sizeof(key[0]) + hot.capacity() * sizeof(ContactHot) +
           bonds.capacity() * sizeof(BondRecord);
}

}  // namespace demcal
