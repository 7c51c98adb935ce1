#include "core/engine/snapshot.h"

#include <algorithm>
#include <cmath>

#include "core/engine/min_image.h"

namespace demcal {

namespace {

// |F| of one contact: the linear, dashpot and bond parts, normal and shear [N].
double contact_force_magnitude(const ContactState& st) {
    return std::hypot(st.fn + st.fdn + st.pb_fn, st.fs + st.fds + st.pb_fs);
}

double min_image_or_open(double d, double period) { return period <= 0.0 ? d : min_image(d, period); }

}  // namespace

BondCounts ParticleSnapshot::bond_counts() const {
    BondCounts n;
    for (BondState s : bond_state) {
        if (s == BondState::bonded) ++n.intact;
        else if (s == BondState::broken_tension) ++n.broken_tension;
        else if (s == BondState::broken_shear) ++n.broken_shear;
    }
    return n;
}

namespace {

ContactState state_of(const ContactStore& c, std::size_t k) { return c.state(k); }
const ContactState& state_of(const PairList& c, std::size_t k) { return c.state[k]; }

template <class List>
void fill_snapshot_from(const Bodies& b, const List& contacts, const std::vector<double>& x_ref,
                   const std::vector<double>& y_ref, double period_x, ParticleSnapshot& out) {
    const std::size_t n = b.size();
    out.x.assign(b.x.begin(), b.x.end());
    out.y.assign(b.y.begin(), b.y.end());
    out.radius.assign(b.radius.begin(), b.radius.end());
    out.vx.assign(b.vx.begin(), b.vx.end());
    out.vy.assign(b.vy.begin(), b.vy.end());
    const bool ref = x_ref.size() == n && y_ref.size() == n;
    out.dx.assign(n, 0.0);
    out.dy.assign(n, 0.0);
    if (ref)
        for (std::size_t i = 0; i < n; ++i) {
            out.dx[i] = min_image_or_open(b.x[i] - x_ref[i], period_x);
            out.dy[i] = b.y[i] - y_ref[i];
        }
    out.contact_force.assign(n, 0.0);
    out.bond_i.clear();
    out.bond_j.clear();
    out.bond_state.clear();
    for (std::size_t c = 0; c < contacts.size(); ++c) {
        const auto i = static_cast<std::uint32_t>(contacts.key[c] >> 32);
        const auto j = static_cast<std::uint32_t>(contacts.key[c] & 0xffffffffu);
        const ContactState st = state_of(contacts, c);
        const double f = contact_force_magnitude(st);
        out.contact_force[i] += f;
        out.contact_force[j] += f;
        if (st.bond == BondState::none) continue;
        out.bond_i.push_back(i);
        out.bond_j.push_back(j);
        out.bond_state.push_back(st.bond);
    }
}

}  // namespace

void fill_snapshot(const Bodies& b, const ContactStore& contacts, const std::vector<double>& x_ref,
                   const std::vector<double>& y_ref, double period_x, ParticleSnapshot& out) {
    fill_snapshot_from(b, contacts, x_ref, y_ref, period_x, out);
}

void fill_snapshot(const Bodies& b, const PairList& contacts, const std::vector<double>& x_ref,
                   const std::vector<double>& y_ref, double period_x, ParticleSnapshot& out) {
    fill_snapshot_from(b, contacts, x_ref, y_ref, period_x, out);
}

void take_snapshot(const World& w, const std::vector<double>& x_ref, const std::vector<double>& y_ref,
                   ParticleSnapshot& s) {
    s.time_s = w.time();
    const auto& periodic = w.settings().periodic_x;
    const double period = periodic ? periodic->second - periodic->first : 0.0;
    fill_snapshot(w.bodies(), w.contacts(), x_ref, y_ref, period, s);
    for (std::uint32_t i = 0; i < w.bodies().size(); ++i) {
        const Vec2 v = w.synced_velocity(i);
        s.vx[i] = v.x;
        s.vy[i] = v.y;
    }
    const PairList& wc = w.wall_contacts();
    for (std::size_t c = 0; c < wc.size(); ++c)
        s.contact_force[wc.key[c] >> 32] += contact_force_magnitude(wc.state[c]);
}

ParticleSnapshot take_snapshot(const World& w, std::string label, const std::vector<double>& x_ref,
                               const std::vector<double>& y_ref) {
    ParticleSnapshot s;
    s.label = std::move(label);
    take_snapshot(w, x_ref, y_ref, s);
    return s;
}

SnapshotSchedule::SnapshotSchedule(const World& w, std::vector<double> times, double t0)
    : times_(std::move(times)), t0_(t0), x_ref_(w.bodies().x), y_ref_(w.bodies().y) {
    std::sort(times_.begin(), times_.end());
}

void SnapshotSchedule::poll(const World& w, std::vector<ParticleSnapshot>& out) {
    // The first step at or after the chosen time: within one timestep of it.
    while (next_ < times_.size() && w.time() - t0_ >= times_[next_]) {
        ++next_;
        std::string label = std::to_string(next_);
        label.insert(label.begin(), 't');  // (not "t" + ...: GCC 12's -Wrestrict false positive)
        out.push_back(take_snapshot(w, std::move(label), x_ref_, y_ref_));
        out.back().time_s -= t0_;  // the time the user chose: since t0
    }
}

}  // namespace demcal
