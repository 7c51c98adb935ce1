#include "core/engine/contact_model.h"

#include "core/engine/contact_kernel.h"

#include "core/validation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace demcal {

double dashpot_timestep_factor(double beta) {
    // Written as 1/(sqrt(1+b^2)+b) to stay accurate for large beta (no cancellation). Without a
    // dashpot the formula is exactly 1: returned without its square root and division (the
    // timestep estimate runs at every rebuild, every few steps in genesis).
    if (beta == 0.0) return 1.0;
    return 1.0 / (std::sqrt(1.0 + beta * beta) + beta);
}

double dashpot_inflated(double k, double beta) {
    if (beta == 0.0) return k;  // k / (1 * 1), exactly
    const double f = dashpot_timestep_factor(beta);
    return k / (f * f);
}

double contact_mass(double m1, double m2) {
    if (std::isinf(m1) && std::isinf(m2)) return 0.0;  // nothing free to damp
    if (std::isinf(m1)) return m2;
    if (std::isinf(m2)) return m1;
    return m1 * m2 / (m1 + m2);
}

ContactConfig mix_ball_ball(const ContactModelDef& def, double r1, double r2, double m1, double m2) {
    const LinearDef& lin = def.linear;
    ContactConfig c;
    // Deformability method in 2D with t = 1: A = 2 min(R1,R2) t, L = R1 + R2.
    const double area = 2.0 * std::min(r1, r2);
    const double length = r1 + r2;
    c.kn = area * lin.emod / length;
    c.ks = c.kn / lin.kratio;
    const double mc = contact_mass(m1, m2);
    c.cn = 2.0 * lin.dp_nratio * std::sqrt(mc * c.kn);
    c.cs = 2.0 * lin.dp_sratio * std::sqrt(mc * c.ks);
    c.fric = lin.fric;
    c.dt_kn = dashpot_inflated(c.kn, lin.dp_nratio);
    c.dt_ks = dashpot_inflated(c.ks, lin.dp_sratio);
    c.dp_mode = static_cast<std::uint8_t>(lin.dp_mode);
    c.lin_mode = static_cast<std::uint8_t>(lin.lin_mode);
    return c;
}

ContactConfig mix_ball_wall(const WallMaterial& wall, double r, double m) {
    ContactConfig c;
    // Ball-wall: A = 2 R t, L = R, so k_n = 2 E_w t; m_c = m_ball.
    c.kn = 2.0 * wall.emod;
    c.ks = c.kn / wall.kratio;
    (void)r;
    c.cn = 2.0 * wall.dp_nratio * std::sqrt(m * c.kn);
    c.cs = 2.0 * wall.dp_sratio * std::sqrt(m * c.ks);
    c.fric = wall.fric;
    c.dt_kn = dashpot_inflated(c.kn, wall.dp_nratio);
    c.dt_ks = dashpot_inflated(c.ks, wall.dp_sratio);
    return c;
}

void install_bond(const BondDef& def, double r1, double r2, double ten, double coh,
                  ContactConfig& cfg, ContactState& st) {
    const BondGeometry g = bond_geometry(def.pb_rmul, def.pb_emod, def.pb_kratio, r1, r2);
    cfg.pb_radius = g.radius;
    cfg.pb_area = g.area;
    cfg.pb_inertia = g.inertia;
    cfg.pb_kn_area = g.kn_area;
    cfg.pb_ks_area = g.ks_area;
    cfg.pb_kn_inertia = g.kn_inertia;
    cfg.pb_ten = ten;
    cfg.pb_coh = coh;
    cfg.pb_tan_fa = std::tan(def.pb_fa * std::numbers::pi / 180.0);
    cfg.pb_mcf = def.pb_mcf;
    // The bond springs add to the timestep stiffness (they are not dashpot-inflated: the
    // dashpot coefficient is set by the linear stiffness only, physics.md §1.2).
    cfg.dt_kn += cfg.pb_kn_area;
    cfg.dt_ks += cfg.pb_ks_area;
    st.pb_fn = st.pb_fs = st.pb_m = 0.0;  // a new bond is stress-free
    st.bond = BondState::bonded;
}

double bond_tensile_stress(const ContactConfig& cfg, const ContactState& st) {
    return kernel::bond_tensile_stress(cfg, st);
}

double bond_shear_stress(const ContactConfig& cfg, const ContactState& st) {
    return kernel::bond_shear_stress(cfg, st);
}

double linear_strain_energy(const ContactConfig& cfg, const ContactState& st) {
    return kernel::linear_strain_energy(cfg, st);
}

double bond_strain_energy(const ContactConfig& cfg, const ContactState& st) {
    return kernel::bond_strain_energy(cfg, st);
}

ContactResultant update_contact(const ContactConfig& cfg, ContactState& st,
                                const ContactKinematics& kin) {
    return kernel::update_contact(cfg, st, kin);
}

void validate_model(const ContactModelDef& m, const std::string& p) {
    check::positive(m.linear.emod, p + "/emod");
    check::positive(m.linear.kratio, p + "/kratio");
    check::non_negative(m.linear.fric, p + "/fric");
    check::non_negative(m.linear.dp_nratio, p + "/dp_nratio");
    check::non_negative(m.linear.dp_sratio, p + "/dp_sratio");
    check::require(m.linear.dp_mode >= 0 && m.linear.dp_mode <= 3, p + "/dp_mode", "must be 0, 1, 2 or 3", m.linear.dp_mode);
    check::require(m.linear.lin_mode == 0 || m.linear.lin_mode == 1, p + "/lin_mode", "must be 0 or 1", m.linear.lin_mode);
    if (m.kind == ContactModelKind::linearpbond) {
        check::positive(m.bond.pb_emod, p + "/pb_emod");
        check::positive(m.bond.pb_kratio, p + "/pb_kratio");
        check::positive(m.bond.pb_rmul, p + "/pb_rmul");
        check::non_negative(m.bond.pb_mcf, p + "/pb_mcf");
        check::require(m.bond.pb_mcf <= 1.0, p + "/pb_mcf", "must be in [0, 1]", m.bond.pb_mcf);
        check::non_negative(m.bond.pb_ten, p + "/pb_ten");
        check::non_negative(m.bond.pb_ten_sd, p + "/pb_ten_sd");
        check::non_negative(m.bond.pb_coh, p + "/pb_coh");
        check::non_negative(m.bond.pb_coh_sd, p + "/pb_coh_sd");
        check::finite(m.bond.pb_fa, p + "/pb_fa");
        check::require(m.bond.pb_fa >= 0.0 && m.bond.pb_fa < 90.0, p + "/pb_fa", "must be in [0, 90) degrees", m.bond.pb_fa);
    }
}

}  // namespace demcal
