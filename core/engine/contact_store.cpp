#include "core/engine/contact_store.h"

#include "core/engine/neighbor_grid.h"

#include <cmath>
#include <numbers>

#ifdef DEMCAL_HAVE_OPENMP
#include <omp.h>
#endif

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
    if (bond[k] != BondState::bonded) return BondGeometry{};
    return demcal::bond_geometry(model.pb_rmul, model.pb_emod, model.pb_kratio, ri, rj);
}

ContactConfig ContactStore::config(std::size_t k, const std::vector<double>& radius) const {
    ContactConfig c;
    c.kn = kn[k];
    c.ks = ks[k];
    c.cn = cn[k];
    c.cs = cs[k];
    c.fric = model.fric;
    c.dp_mode = model.dp_mode;
    c.lin_mode = model.lin_mode;
    // as mix_ball_ball and install_bond computed them
    c.dt_kn = dashpot_inflated(kn[k], model.dp_nratio);
    c.dt_ks = dashpot_inflated(ks[k], model.dp_sratio);
    if (bond[k] != BondState::none) {
        const BondGeometry g = bond_geometry(k, radius[key_first(key[k])], radius[key_second(key[k])]);
        c.pb_kn_area = g.kn_area;
        c.pb_ks_area = g.ks_area;
        c.pb_kn_inertia = g.kn_inertia;
        c.pb_radius = g.radius;
        c.pb_area = g.area;
        c.pb_inertia = g.inertia;
        c.pb_ten = pb_ten[k];
        c.pb_coh = pb_coh[k];
        c.pb_tan_fa = model.pb_tan_fa;
        c.pb_mcf = model.pb_mcf;
        if (bond[k] == BondState::bonded) {
            c.dt_kn += g.kn_area;
            c.dt_ks += g.ks_area;
        }
    }
    return c;
}

ContactState ContactStore::state(std::size_t k) const {
    ContactState s;
    s.fn = fn[k];
    s.fs = fs[k];
    s.fdn = fdn[k];
    s.fds = fds[k];
    s.pb_fn = pb_fn[k];
    s.pb_fs = pb_fs[k];
    s.pb_m = pb_m[k];
    s.bond = bond[k];
    s.slipping = slipping[k] != 0;
    s.touching = touching[k] != 0;
    s.carried = carried[k];
    s.carry_age = carry_age[k];
    return s;
}

void ContactStore::set(std::size_t k, const ContactConfig& cfg, const ContactState& st) {
    // a non-zero value ends dashpot_free(); any value may be the last non-zero one overwritten
    if (cfg.cn != 0.0 || cfg.cs != 0.0 || st.fdn != 0.0 || st.fds != 0.0) dashpot_free_ = false;
    if (!dashpot_free_) dashpot_rescan_due_ = true;
    kn[k] = cfg.kn;
    ks[k] = cfg.ks;
    cn[k] = cfg.cn;
    cs[k] = cfg.cs;
    fn[k] = st.fn;
    fs[k] = st.fs;
    fdn[k] = st.fdn;
    fds[k] = st.fds;
    carried[k] = st.carried;
    carry_age[k] = st.carry_age;
    slipping[k] = st.slipping ? 1 : 0;
    touching[k] = st.touching ? 1 : 0;
    bond[k] = st.bond;
    // a contact that was never bonded has no bond fields (the exchange form's are zero then)
    const bool has_bond = st.bond != BondState::none;
    pb_ten[k] = has_bond ? cfg.pb_ten : 0.0;
    pb_coh[k] = has_bond ? cfg.pb_coh : 0.0;
    pb_fn[k] = has_bond ? st.pb_fn : 0.0;
    pb_fs[k] = has_bond ? st.pb_fs : 0.0;
    pb_m[k] = has_bond ? st.pb_m : 0.0;
}

void ContactStore::move_entries(const std::vector<EntryMove>& moves, int threads) {
    // A merge that inserts a new pair moves every entry after it, in each of the 19 arrays: at a
    // 31 400-disk genesis's rebuilds (every 10 to 50 cycles) that was 2 % of its main thread.
    // The arrays are independent, so thread t takes every nt-th of them.
    constexpr std::size_t parallel_min_moves = 4096;
    const int team = moves.size() >= parallel_min_moves ? threads : 1;
#pragma omp parallel num_threads(team) if (team > 1)
    {
#ifdef DEMCAL_HAVE_OPENMP
        const int t = omp_get_thread_num(), nt = omp_get_num_threads();
#else
        const int t = 0, nt = 1;
#endif
        int a = 0;
        for_each_array([&](auto& v) {
            if (a++ % nt == t) apply_moves(v, moves);
        });
    }
}

void ContactStore::init_entry(std::size_t k, std::uint64_t pair, const ContactConfig& cfg) {
    set(k, cfg, ContactState{});
    key[k] = pair;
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
    resize(list.size());
    key = list.key;
    dissipated = DissipatedEnergy{};
    for (std::size_t k = 0; k < list.size(); ++k) {
        const ContactState& st = list.state[k];
        set(k, list.config[k], st);
        dissipated.add({st.e_dashpot, st.e_slip, st.e_break});
    }
}

void ContactStore::rescan_dashpots() {
    dashpot_rescan_due_ = false;
    for (std::size_t k = 0; k < size(); ++k) {
        if (cn[k] != 0.0 || cs[k] != 0.0 || fdn[k] != 0.0 || fds[k] != 0.0) {
            dashpot_free_ = false;
            return;
        }
    }
    dashpot_free_ = true;
}

std::size_t ContactStore::memory_bytes() const {
    std::size_t n = 0;
    for_each_array([&](const auto& v) { n += v.capacity() * sizeof(v[0]); });
    return n;
}

}  // namespace demcal
