#pragma once
// ParticleSnapshot: what a user looks at in ParaView or the web view — the disks of a world at
// one instant (centre, radius, velocity, displacement since a reference state, the load each
// disk carries) and every bond as a line with its state.
//
// Design note. A snapshot is a plain copy in structure-of-arrays form, taken between steps; it
// owns no reference into the World, so a scene can keep a few (a UCS keeps the peak and the end)
// and io/ writes them as JSON, CSV or VTK later. Taking one is O(disks + contacts) and allocates
// only when it grows (assigning into an existing snapshot reuses its capacity), so a UCS can
// retake its peak snapshot at every new maximum.
// Rejected: keeping the whole World at the peak (contact configs are most of the memory and not
// needed to look at a specimen), writing files from the core (the core does no I/O).
//
// Bonds: every pair of the contact list that is, or was, bonded. A broken bond stays in the
// list while its disks are within the contact search margin; a crack that opened wider than
// that has left the list, exactly as World::bond_counts() counts it, so a snapshot's bond
// states add up to the bond_counts() of the same instant.

#include <cstdint>
#include <string>
#include <vector>

#include "core/engine/world.h"

namespace demcal {

struct ParticleSnapshot {
    std::string label;                 // "specimen", "peak", "end", "t1", ...
    double time_s = 0.0;               // [s] world time of the snapshot (0 for a specimen; for a
                                       // SnapshotSchedule's, the time since its t0)
    // per disk
    std::vector<double> x, y;          // [m] centre
    std::vector<double> radius;        // [m]
    std::vector<double> vx, vy;        // [m/s] velocity
    std::vector<double> dx, dy;        // [m] displacement since the scene's reference state
    std::vector<double> contact_force; // [N] sum over the disk's contacts of |F| (linear +
                                       // dashpot + bond force); the resultant would be ~0 in
                                       // equilibrium, this is the load the disk carries
    // per bond (a pair that is or was bonded)
    std::vector<std::uint32_t> bond_i, bond_j;  // body ids, i < j
    std::vector<BondState> bond_state;          // bonded, broken_tension or broken_shear

    std::size_t disks() const { return x.size(); }
    std::size_t bonds() const { return bond_i.size(); }
    BondCounts bond_counts() const;
};

// Fills `out` from bodies and their ball-ball contact list. x_ref / y_ref (same size as bodies,
// or empty for zero displacement) are the reference positions [m]; period_x [m] > 0 makes the
// x displacement the minimum image (a disk that crossed a periodic side has not moved a period).
// Velocities are the bodies' own (half-step) values; take_snapshot() synchronises them.
void fill_snapshot(const Bodies& bodies, const ContactStore& contacts, const std::vector<double>& x_ref,
                   const std::vector<double>& y_ref, double period_x, ParticleSnapshot& out);
void fill_snapshot(const Bodies& bodies, const PairList& contacts, const std::vector<double>& x_ref,
                   const std::vector<double>& y_ref, double period_x, ParticleSnapshot& out);

// Snapshot of a world now: velocities synchronised with the positions, the walls' contact
// forces added to the disks' loads, periodic displacements as minimum images.
ParticleSnapshot take_snapshot(const World& w, std::string label, const std::vector<double>& x_ref = {},
                               const std::vector<double>& y_ref = {});
// The same into an existing snapshot (keeps its label, reuses its capacity).
void take_snapshot(const World& w, const std::vector<double>& x_ref, const std::vector<double>& y_ref,
                   ParticleSnapshot& out);

// Takes snapshots at chosen times [s] after t0 while a scene steps: call poll() after every step.
class SnapshotSchedule {
public:
    // times: [s] after t0, any order; the reference positions are the world's at construction.
    SnapshotSchedule(const World& w, std::vector<double> times, double t0);
    // Takes the snapshots whose time has come (labels "t1", "t2", ... in time order).
    void poll(const World& w, std::vector<ParticleSnapshot>& out);

private:
    std::vector<double> times_;  // [s] absolute, ascending
    std::size_t next_ = 0;
    double t0_ = 0.0;
    std::vector<double> x_ref_, y_ref_;
};

}  // namespace demcal
