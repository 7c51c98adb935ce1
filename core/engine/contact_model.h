#pragma once
// Contact models: `linear` and `linearpbond` with PFC semantics (physics.md §1).
//
// Design: a contact is two small value types kept in parallel arrays by World —
//   ContactConfig: what was mixed once, at creation (stiffnesses, dashpot coefficients, bond
//                  geometry and strengths); read-only in the step loop;
//   ContactState:  what changes every step (forces, moment, bond state, dissipated energy).
// The force law is one pure function, update_contact(), over (config, state, kinematics): no
// members, no globals, no I/O, so it is tested alone against closed forms (tests/core).
//
// Switching (issue 10). The linear part acts only while the gap is <= 0, so its stiffness jumps
// on the step on which a contact closes or opens. update_contact() loads the springs and an
// unbonded contact's dashpots with only the closed fraction of that step (PFC's activation
// correction overlap/|d_dn| [S9], applied to both lin_modes, the shear spring and the opening
// step too), so lin_mode 1 equals lin_mode 0 for a contact that closed during the run. The
// energy the leapfrog still makes or loses at the jump is cancelled by World (switch_corrections).
// Chosen over an exact split of the step, which would sub-step every body of the contact.
//
// Sign conventions (physics.md §0): the normal n runs from piece 1 to piece 2, t = n turned +90°.
// Normal forces are compression-positive. The force on piece 2 is (Fn_total) n + (Fs_total) t and
// piece 1 gets the opposite; the bond moment acts +M on piece 2 and -M on piece 1.
// (physics.md §1.4 writes the normal part on piece 2 as -(Fn) n; with n from 1 to 2 and Fn
// compression-positive a compressive force must push piece 2 along +n, so we use +Fn n here.)

#include <cstdint>
#include <string>

namespace demcal {

enum class ContactModelKind : std::uint8_t { linear, linearpbond };

// The linear component (deformability method). Defaults: the paper's Table 3.1.
struct LinearDef {
    double emod = 55e9;      // [Pa] effective modulus E*; k_n = A E*/L (physics.md §1.1)
    double kratio = 1.0;     // [-] k_n / k_s
    double fric = 0.4;       // [-] Coulomb friction coefficient
    double dp_nratio = 0.0;  // [-] normal critical damping ratio beta_n
    double dp_sratio = 0.0;  // [-] shear critical damping ratio beta_s
    int dp_mode = 0;         // 0 full; 1 no-tension normal dashpot (unbonded); 2 no shear dashpot
                             // while slipping; 3 = 1 and 2
    int lin_mode = 0;        // 0 absolute normal force k_n*overlap; 1 incremental
};

// The parallel bond. Defaults: the paper's Table 3.1 (pb_mcf, pb_rmul not given: 1).
struct BondDef {
    double pb_emod = 55e9;     // [Pa] bond effective modulus; kbar_n = pb_emod / L  [Pa/m]
    double pb_kratio = 1.0;    // [-] kbar_n / kbar_s
    double pb_rmul = 1.0;      // [-] bond radius multiplier lambda
    double pb_mcf = 1.0;       // [-] moment-contribution factor
    double pb_ten = 70e6;      // [Pa] tensile strength (mean)
    double pb_ten_sd = 0.0;    // [Pa] standard deviation of the tensile strength
    double pb_coh = 150e6;     // [Pa] cohesion (mean)
    double pb_coh_sd = 0.0;    // [Pa] standard deviation of the cohesion
    double pb_fa = 30.0;       // [deg] friction angle of the bond shear strength
};

struct ContactModelDef {
    ContactModelKind kind = ContactModelKind::linearpbond;
    LinearDef linear;
    BondDef bond;
};

// Material of a wall's contacts with balls (walls carry no bonds).
struct WallMaterial {
    double emod = 100e9;     // [Pa] wall effective modulus; ball-wall k_n = 2 R E_w / R = 2 E_w t
    double kratio = 1.0;     // [-]
    double fric = 0.0;       // [-]
    double dp_nratio = 0.0;  // [-]
    double dp_sratio = 0.0;  // [-]
};

enum class BondState : std::uint8_t { none = 0, broken_tension = 1, broken_shear = 2, bonded = 3 };

struct ContactConfig {
    double kn = 0.0;        // [N/m] linear normal stiffness
    double ks = 0.0;        // [N/m] linear shear stiffness
    double cn = 0.0;        // [N s/m] normal dashpot coefficient 2 beta_n sqrt(m_c k_n)
    double cs = 0.0;        // [N s/m] shear dashpot coefficient
    double fric = 0.0;      // [-]
    double dt_kn = 0.0;     // [N/m] normal stiffness for the timestep, incl. dashpot inflation
    double dt_ks = 0.0;     // [N/m] shear stiffness for the timestep, incl. dashpot inflation
    // parallel bond (all zero while never bonded)
    double pb_kn_area = 0.0;     // [N/m] kbar_n * Abar
    double pb_ks_area = 0.0;     // [N/m] kbar_s * Abar
    double pb_kn_inertia = 0.0;  // [N m/rad] kbar_n * Ibar
    double pb_radius = 0.0;      // [m] Rbar
    double pb_area = 0.0;        // [m^2] Abar = 2 Rbar t
    double pb_inertia = 0.0;     // [m^4] Ibar = 2/3 Rbar^3 t
    double pb_ten = 0.0;         // [Pa] this contact's tensile strength
    double pb_coh = 0.0;         // [Pa] this contact's cohesion
    double pb_tan_fa = 0.0;      // [-] tan(friction angle)
    double pb_mcf = 1.0;         // [-]
    std::uint8_t dp_mode = 0;
    std::uint8_t lin_mode = 0;
};

struct ContactState {
    double fn = 0.0;      // [N] linear normal force (>= 0, compression)
    double fs = 0.0;      // [N] linear shear force
    double fdn = 0.0;     // [N] normal dashpot force
    double fds = 0.0;     // [N] shear dashpot force
    double pb_fn = 0.0;   // [N] bond normal force (compression-positive)
    double pb_fs = 0.0;   // [N] bond shear force
    double pb_m = 0.0;    // [N m] bond moment
    double e_dashpot = 0.0;  // [J] energy dissipated by the dashpots (cumulative)
    double e_slip = 0.0;     // [J] energy dissipated by frictional slip (cumulative)
    double e_break = 0.0;    // [J] bond strain energy released when the bond broke
    BondState bond = BondState::none;
    bool slipping = false;
    bool touching = false;   // the linear part was closed (gap <= 0) at the last update
    std::uint8_t carry_age = 0;  // switching corrections it went through since it last
                                 // switched (World::switch_corrections gives up at 16)
    float carried = 0.0f;    // [J] switching energy defect not yet cancelled (World, see
                             // World::switch_corrections); both fit in the padding
};

// Relative motion of piece 2 with respect to piece 1 over one step (physics.md §0).
// d_dn is the exact change of the gap over the step (gap at the start minus gap at the end), not
// the contact-point velocity projected on the end-of-step normal: so an incremental normal force
// equals the stiffness times the total change of the gap, and a rigid rotation does no work.
struct ContactKinematics {
    double gap = 0.0;      // [m] surface gap at the end of the step (negative = overlap)
    double d_dn = 0.0;     // [m] normal displacement increment, positive when closing
    double d_ds = 0.0;     // [m] shear displacement increment along t
    double d_theta = 0.0;  // [rad] relative rotation increment (omega_2 - omega_1) dt
    double dt = 0.0;       // [s]
};

// The resultant on piece 2, in the contact frame.
struct ContactResultant {
    double fn = 0.0;      // [N] along n (compression pushes piece 2 along +n)
    double fs = 0.0;      // [N] along t
    double moment = 0.0;  // [N m] bond moment on piece 2
    bool broke = false;   // the bond broke in this update
};

// Validates a model's parameters once at the boundary (STYLE §9): throws InputError naming the
// field (prefixed with `prefix`, e.g. "/contact"), the value and the valid range. Shared by
// every scene.
void validate_model(const ContactModelDef& model, const std::string& prefix);

// Advances one contact by one step. Pure: reads config and kinematics, updates state.
ContactResultant update_contact(const ContactConfig& cfg, ContactState& st,
                                const ContactKinematics& kin);

// Mixing (once, at creation). m1, m2 in [kg], radii in [m]; thickness t = 1 m.
// The dashpot's inertial mass is m_c = m1 m2 / (m1 + m2); a piece of infinite mass (a disk with
// every DOF fixed, passed as m = +inf) gives m_c = the other piece's mass, as a wall does
// (physics.md §1.2: m_c = m1 for ball-wall), so beta is the damping ratio of the oscillator the
// free disk forms with it in both cases.
ContactConfig mix_ball_ball(const ContactModelDef& def, double r1, double r2, double m1, double m2);
// Inertial mass of a contact between pieces of mass m1, m2 [kg] (either may be +inf).
double contact_mass(double m1, double m2);
ContactConfig mix_ball_wall(const WallMaterial& wall, double r, double m);

// The geometry and stiffness of a parallel bond between disks of radii r1, r2 (physics.md §1.3,
// t = 1 m). One function for install_bond and for the step loop, which derives them from the
// radii instead of storing them (issue 12): the same operations in the same order, so the same
// bits. Symmetric in r1, r2.
struct BondGeometry {
    double radius;      // [m] Rbar = lambda min(R1, R2)
    double area;        // [m^2] Abar = 2 Rbar t
    double inertia;     // [m^4] Ibar = 2/3 Rbar^3 t
    double kn_area;     // [N/m] kbar_n Abar
    double ks_area;     // [N/m] kbar_s Abar
    double kn_inertia;  // [N m/rad] kbar_n Ibar
};
// UnitKratio: the caller knows pb_kratio is 1 (the paper's), and kbar_s is kbar_n without the
// division (x / 1.0 is x: the same bits; the vectorised geometry is short of divisions).
template <bool UnitKratio = false>
inline BondGeometry bond_geometry(double pb_rmul, double pb_emod, double pb_kratio, double r1, double r2) {
    BondGeometry g;
    g.radius = pb_rmul * (r2 < r1 ? r2 : r1);
    const double kbar_n = pb_emod / (r1 + r2);  // [Pa/m]
    const double kbar_s = UnitKratio ? kbar_n : kbar_n / pb_kratio;
    g.area = 2.0 * g.radius;
    g.inertia = 2.0 / 3.0 * g.radius * g.radius * g.radius;
    g.kn_area = kbar_n * g.area;
    g.ks_area = kbar_s * g.area;
    g.kn_inertia = kbar_n * g.inertia;
    return g;
}

// Installs a stress-free parallel bond with the given strengths (physics.md §1.3).
void install_bond(const BondDef& def, double r1, double r2, double ten, double coh,
                  ContactConfig& cfg, ContactState& st);

// sqrt(1+beta^2) - beta: the damped central-difference stability factor (physics.md §7).
double dashpot_timestep_factor(double beta);
// Timestep stiffness of a spring k [N/m] with a lagged dashpot of ratio beta:
// k / (sqrt(1+b^2) - b)^2 (physics.md §7).
double dashpot_inflated(double k, double beta);

// Stored elastic energies of one contact [J].
double linear_strain_energy(const ContactConfig& cfg, const ContactState& st);
double bond_strain_energy(const ContactConfig& cfg, const ContactState& st);

// Peripheral bond stresses (tension-positive sigma) [Pa].
double bond_tensile_stress(const ContactConfig& cfg, const ContactState& st);
double bond_shear_stress(const ContactConfig& cfg, const ContactState& st);

}  // namespace demcal
