#pragma once
// The energy ledger (physics.md §1.4, the paper's Eq. 2.4): what is stored, what was dissipated
// and what the boundaries did. For an exact integrator, stored + dissipated - work is constant;
// the explicit scheme makes it constant to O(dt^2) at beta = 0 and O(dt) with dashpots.

#include "core/engine/contact_model.h"

namespace demcal {

struct EnergyLedger {
    double kinetic = 0.0;         // [J] translational + rotational, at the synchronised full step
    double strain_linear = 0.0;   // [J] 1/2 Fn^2/kn + 1/2 Fs^2/ks over touching contacts
    double strain_bond = 0.0;     // [J] bond springs (normal, shear, bending)
    double dashpot = 0.0;         // [J] dissipated by the contact dashpots
    double slip = 0.0;            // [J] dissipated by frictional slip
    double local_damping = 0.0;   // [J] taken by local (non-viscous) damping
    double bond_break = 0.0;      // [J] bond strain energy released when bonds broke
    double absorbed = 0.0;        // [J] taken by viscous (quiet) boundaries
    double boundary_work = 0.0;   // [J] work done on the disks by walls, drivers and constraints

    // One contact's terms: its strain energies (the kernel's) and what it dissipated.
    void add_contact(const ContactConfig& cfg, const ContactState& st) {
        strain_linear += linear_strain_energy(cfg, st);
        strain_bond += bond_strain_energy(cfg, st);
        dashpot += st.e_dashpot;
        slip += st.e_slip;
        bond_break += st.e_break;
    }

    double stored() const { return kinetic + strain_linear + strain_bond; }
    double dissipated() const { return dashpot + slip + local_damping + bond_break + absorbed; }
    // Constant in time for exact bookkeeping (equal to the initial stored energy).
    double balance() const { return stored() + dissipated() - boundary_work; }

    // What changed since `before`, term by term. Take a run's balance change from this, never
    // as balance() - before.balance(): a term that only grew before the run (a specimen's
    // settling books ~1e8 J of local damping) makes both totals so large that the few nJ a run
    // creates or loses round away to exactly 0.
    EnergyLedger change_since(const EnergyLedger& before) const {
        EnergyLedger d;
        d.kinetic = kinetic - before.kinetic;
        d.strain_linear = strain_linear - before.strain_linear;
        d.strain_bond = strain_bond - before.strain_bond;
        d.dashpot = dashpot - before.dashpot;
        d.slip = slip - before.slip;
        d.local_damping = local_damping - before.local_damping;
        d.bond_break = bond_break - before.bond_break;
        d.absorbed = absorbed - before.absorbed;
        d.boundary_work = boundary_work - before.boundary_work;
        return d;
    }
};

}  // namespace demcal
