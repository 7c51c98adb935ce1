#pragma once
// World: a 2D DEM system of disks and straight walls, advanced by one explicit step at a time.
//
// Design note.
// - The step is a named list of stages, written once (step()):
//     integrate -> detect contacts -> contact & bond forces (+ breakage) -> boundaries
//     -> switching corrections -> constraint work -> local damping -> measure (energy, guards)
//   Velocities live at half steps, positions at full steps (velocity Verlet / leapfrog as PFC,
//   physics.md §2); the dashpots see the step's relative displacement over dt.
// - Energy: the ledger uses the leapfrog's own energy, kinetic 1/2 m v^{n-1/2}.v^{n+1/2} and
//   every non-conservative force booked over the centred step; it is exactly constant for linear
//   springs. Where a contact's linear spring switches inside a step, the defect the jump leaves
//   is cancelled by a one-step central force (switch_corrections), so undamped runs whose
//   contacts open and close conserve energy too (README, "Physics notes").
// - Contacts are found on a cell grid with a Verlet margin: every pair closer than `margin` is a
//   candidate and keeps its state; the list is rebuilt only when some body has moved more than
//   half the margin. Bonded pairs stay in the list whatever their distance.
// - Determinism: every body's contact forces are summed in contact order, on any thread count
//   (contact_forces: each thread owns a contiguous range of contacts and adds directly to the
//   bodies it touches first; the later threads' terms of those are added after the loop, in
//   order), so the result is bit-identical for any thread count. Energy sums are serial at
//   record time.
// - No heap allocation in a step without a rebuild or a bond break once the buffers have grown
//   to their working size. A rebuild reuses the lists' capacity but allocates its merge plan
//   (World::merge_candidates) and, above 16 384 bodies on a team, the later threads' pair lists
//   of the neighbour search (released after the join: kept, they would add 8 B per pair to the
//   state); a rebuild or a bond break allocates the timestep estimate's per-body sums (72 B per
//   disk, held for the call: compute_timestep).
// - Rejected: per-thread force buffers summed at the end (a summation order that depends on the
//   thread count), per-contact force slots gathered per body through a table (the former design:
//   36 B per contact written and read back every step), linked cells with pointers (poor
//   locality), full O(N^2) search.

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/engine/bodies.h"
#include "core/engine/contact_model.h"
#include "core/engine/contact_store.h"
#include "core/engine/energy.h"
#include "core/engine/neighbor_grid.h"
#include "core/run_context.h"
#include "core/engine/vec2.h"

namespace demcal {

// A time function for boundary drivers.
struct TimeFunction {
    enum class Kind { constant, ramp, one_minus_cos_pulse };
    Kind kind = Kind::constant;
    double amplitude = 0.0;   // value (or peak) in the driver's unit
    double frequency = 0.0;   // [Hz] for the pulse: v = A/2 (1 - cos 2 pi f t), 0 <= t <= 1/f
    double ramp_time = 0.0;   // [s] for ramp: linear from 0 to A over ramp_time, then A
    double delay = 0.0;       // [s] the function starts at t = delay (zero before, for ramps and pulses)
    double value(double t) const;
};

// A straight rigid wall segment p0 -> p1 interacting with disks on either side.
struct Wall {
    Vec2 p0, p1;             // [m]
    Vec2 velocity;           // [m/s] prescribed translation velocity
    WallMaterial material;
    // Servo control (physics.md §3.2): velocity along `servo_axis` (unit, pointing into the
    // material) = gain * (target - measured stress), capped at servo_max_speed.
    bool servo = false;
    Vec2 servo_axis;
    double servo_target = 0.0;     // [Pa] target normal stress on the wall
    double servo_gain = 0.0;       // [m/(s Pa)]
    double servo_max_speed = 0.0;  // [m/s]
    // runtime
    Vec2 force;              // [N] force the disks exert on the wall in the last step
    Vec2 force_prev;         // [N]
    Vec2 displacement;       // [m] since creation
    double length() const { return (p1 - p0).norm(); }
    // Normal stress on the wall from the disks [Pa], measured along servo_axis (t = 1 m).
    double stress_along(Vec2 axis) const { return -force.dot(axis) / length(); }
};

// Prescribes the velocity of some bodies along one axis (a fixed DOF): e.g. the wave source.
struct VelocityDriver {
    std::vector<std::uint32_t> bodies;
    Dof dof = dof_x;        // dof_x or dof_y
    TimeFunction fn;        // [m/s]
};

// Applies an external force to some bodies: F = scale[k] * fn(t) along `direction`.
struct ForceDriver {
    std::vector<std::uint32_t> bodies;
    std::vector<double> scale;  // [N per unit of fn]
    Vec2 direction{1.0, 0.0};
    TimeFunction fn;
};

// A viscous (Lysmer) boundary dashpot from a body to the fixed ground:
// F = -cn (v.n) n - cs (v.t) t  (physics.md §5.2).
struct Absorber {
    std::uint32_t body = 0;
    Vec2 normal{1.0, 0.0};
    double cn = 0.0;  // [N s/m]
    double cs = 0.0;  // [N s/m]
};

struct WorldSettings {
    ContactModelDef model;
    double timestep_safety = 0.8;       // [-] f_s in dt = f_s * min_i dt_i
    std::optional<double> timestep;     // [s] override of the automatic timestep
    double margin_fraction = 0.2;       // [-] Verlet margin as a fraction of the mean radius
    std::optional<std::pair<double, double>> periodic_x;  // [m] [x_min, x_max) when periodic
    int guard_interval = 200;           // steps between NaN / blow-up checks
};

struct BondCounts {
    std::size_t intact = 0, broken_tension = 0, broken_shear = 0;
};

class World {
public:
    explicit World(WorldSettings settings);

    // ---- configuration (before or between runs) ----
    Bodies& bodies() {
        damping_idle_ = false;  // the caller may write a damping term or alpha (World::damping)
        return bodies_;
    }
    const Bodies& bodies() const { return bodies_; }
    std::vector<Wall>& walls() { return walls_; }
    const std::vector<Wall>& walls() const { return walls_; }
    std::vector<VelocityDriver>& velocity_drivers() { return velocity_drivers_; }
    std::vector<ForceDriver>& force_drivers() { return force_drivers_; }
    std::vector<Absorber>& absorbers() { return absorbers_; }
    WorldSettings& settings() { return settings_; }
    const WorldSettings& settings() const { return settings_; }

    // Call after adding/removing bodies or walls, or changing radii, masses, fixity or the model:
    // rebuilds the contact list and the timestep. Contact state of surviving pairs is kept.
    void refresh();

    // Installs parallel bonds at every ball-ball contact with gap <= gap_max [m]; strengths
    // scattered with the model's *_sd and this seed. Returns the number of bonds installed.
    std::size_t install_bonds(double gap_max, std::uint64_t seed);
    // Installs a bond on one pair (it becomes a contact if it was not). Returns false if i == j.
    bool install_bond(std::uint32_t i, std::uint32_t j, std::uint64_t seed);
    // Replaces the model (e.g. friction assigned after packing); re-mixes every contact config
    // and keeps bonds and forces.
    void set_model(const ContactModelDef& model);

    // ---- running ----
    // Advances one step. Throws RunError on NaN or energy blow-up (checked every guard_interval).
    void step(const RunContext& ctx);
    // Advances n steps, polling ctx for cancellation every few hundred steps.
    void run(std::uint64_t n, const RunContext& ctx);
    // Names the scene stage now running ("genesis", "settle", "load", "wave", ...; a string
    // literal, kept by pointer): a guard's RunError says in which stage, and at which step of it,
    // the run went bad.
    void set_stage(const char* name) {
        stage_ = name;
        stage_start_ = steps_;
    }
    const char* stage() const { return stage_; }

    // ---- observation ----
    double time() const { return time_; }
    std::uint64_t step_count() const { return steps_; }
    double timestep() const { return dt_; }
    // Stable timestep estimate without the safety factor [s]: the stiffest closed contact or bond
    // (every contact within the margin counted closed), inflated for its dashpot (README physics notes).
    double critical_timestep() const { return dt_critical_; }
    // Ball-ball contacts (compact layout; contact_config(k) / contacts().state(k) give the
    // exchange form, contact_list() all of it).
    const ContactStore& contacts() const { return contacts_; }
    ContactConfig contact_config(std::size_t k) const { return contacts_.config(k, bodies_.radius); }
    PairList contact_list() const { return contacts_.to_pair_list(bodies_.radius); }
    const PairList& wall_contacts() const { return wall_contacts_; }
    EnergyLedger energy() const;
    BondCounts bond_counts() const;
    std::size_t contacts_touching() const;
    // Per-body contact count (touching or bonded), e.g. for floater detection.
    std::vector<int> coordination() const;
    // Velocity at the full step (synchronised with positions) of body i.
    Vec2 synced_velocity(std::uint32_t i) const;
    double synced_omega(std::uint32_t i) const;
    std::uint64_t rebuild_count() const { return rebuilds_; }
    // Contacts the last step's switching corrections handled (switched, or carrying a defect).
    std::size_t switched_last_step() const { return n_switched_; }
    // Switching defects given up since construction (not cancelled within max_carry_steps of
    // their switch; switch_corrections): how many, and their sum [J], which stays in the ledger's
    // balance as numerical error.
    std::uint64_t switch_defects_given_up() const { return n_given_up_; }
    double switch_energy_given_up() const { return e_given_up_; }
    static constexpr int max_carry_steps = 16;
    // Force terms of seam bodies (touched from two threads' contact ranges) the last force stage
    // added after its loop (0 on one thread).
    std::size_t seam_terms_last_step() const { return n_seam_terms_; }
    // Force stages that could have run on several threads and ran on one: the team probe's
    // one-thread windows, and the steps after a probe found one thread faster (contact_forces).
    std::uint64_t force_stages_on_one_thread() const { return team_probe_.on_one; }
    // Bytes held by the world's arrays (capacity), for the memory figures of the benchmarks.
    std::size_t memory_bytes() const;
    // Minimum-image separation x_j - x_i.
    Vec2 separation(std::uint32_t i, std::uint32_t j) const;
    // Drops all contact state and bonds (e.g. after genesis resizes everything).
    void clear_contacts();
    // Replaces the ball-ball contact list (keys sorted ascending, configs and states as saved
    // by contact_list()) and rebuilds around it: restores a saved specimen exactly. Throws
    // InputError when a bond's saved geometry is not the one its disks' radii give.
    void restore_contacts(const PairList& contacts);

private:
    // stages
    void integrate(int threads);
    void detect();
    void contact_forces(int threads);
    // the stages of contact_forces: scratch, zeroed sums, the split and owner table; one
    // thread's range of blocks; the seam terms and switched lists joined in thread order
    void prepare_force_stage(int team_asked, std::size_t n_blocks);
    void force_blocks(std::size_t blk0, std::size_t blk1, std::size_t me, bool owned);
    void join_force_stage();
    // part of contact_forces: the threads' block ranges, their load balance, the owner table
    void block_split(int team, std::size_t n_blocks, std::vector<std::size_t>& split);
    void balance_force_split(int team);
    bool team_probe_wants_one_thread() const;
    // Whether the per-body loops (Verlet, damping) run on the team: as the force stage does.
    bool body_team(int threads) const;
    void team_probe_record(bool one_thread, double wall_s);
    void build_force_owners(const std::vector<std::size_t>& split);
    struct Switched;
    void record_switch(std::size_t c, bool switched, double fn_old, Vec2 n, double d_dn,
                       std::vector<Switched>& out);  // ditto: writes only contact c's carried defect
    void boundary_forces();
    void switch_corrections();
    void constraint_work();
    void damping(int threads);
    void measure(const RunContext& ctx);

    void rebuild();
    void evaluate_at_rest();
    void compute_timestep();
    void wrap_periodic(std::uint32_t i);
    // Mass a contact's dashpot sees for body i [kg]: +inf when every DOF is fixed.
    double inertial_mass(std::uint32_t i) const;
    template <class List>
    void accumulate_retired(const List& list, std::size_t k);
    template <class List, class Mix>
    void merge_candidates(List& list, bool keep_bonded, Mix&& mix);

    WorldSettings settings_;
    Bodies bodies_;
    std::vector<Wall> walls_;
    std::vector<VelocityDriver> velocity_drivers_;
    std::vector<ForceDriver> force_drivers_;
    std::vector<Absorber> absorbers_;

    ContactStore contacts_;   // ball-ball
    PairList wall_contacts_;  // (body << 32) | wall
    std::vector<std::uint64_t> fresh_;  // rebuild: keys of the pairs new to a list
    std::vector<std::uint64_t> candidates_;
    NeighborGrid grid_;

    // contacts whose linear spring closed or opened in this step, in contact order: contact
    // index, energy defect [J], central normal displacement of the step [m]
    struct Switched {
        std::uint32_t contact;
        std::uint32_t i, j;  // its bodies
        double defect;
        double d_central;
        double e;   // [N] the correction force applied
        Vec2 n;     // unit normal from the end-of-step positions (fixed during the corrections)
        double mu;  // dt^2 (1/m_i + 1/m_j) along n, free DOFs only
    };
    // A force-stage term for a seam body (contact_forces), to be added after the loop.
    struct SharedForce {
        std::uint32_t body;
        double fx, fy, torque;  // [N], [N m], signed: added
    };
    // Each force-loop thread appends to its own lists (no shared counter: an atomic slot counter
    // and the sort it needed made a 2-thread wave strip 1.8x slower than 1 thread); thread t's
    // contacts come before thread t+1's, so the lists joined in thread order are in contact
    // order, as one thread would have written them. Padded to a cache line so that the threads'
    // push_backs do not share one.
    struct alignas(64) ForceScratch {
        std::vector<Switched> switched;
        std::vector<SharedForce> shared;
        int broke = 0;  // bonds broken in this step
        double busy_s = 0.0;  // [s] wall time of this thread's force loop in this step
    };
    std::vector<ForceScratch> scratch_;
    // The energy each block of contacts dissipated in this step's force stage, booked into the
    // store's totals in block order by join_force_stage.
    std::vector<StepEnergy> block_energy_;
    // Per body, the force-stage thread that adds its contact forces directly, the first whose
    // range touches it (for the block split owner_split_; empty = not built since the contact
    // list changed); the others list theirs.
    std::vector<std::uint16_t> force_owner_;
    std::vector<std::size_t> owner_split_;
    // The force stage's split of the blocks among its threads (split_[t] .. split_[t+1] for
    // thread t), from each thread's share of the blocks, balanced on the measured loop times.
    std::vector<std::size_t> split_;
    std::vector<double> force_share_;
    std::vector<double> balance_busy_;  // [s] per thread, since the last balance
    std::vector<double> balance_rate_;  // [blocks/s] per thread, scratch of the balance
    int balance_steps_ = 0;
    // The force stage's choice between the team asked for and one thread (contact_forces).
    struct TeamProbe {
        enum class Phase : std::uint8_t { team_window, one_window, settled };
        Phase phase = Phase::team_window;
        int seen = 0;                // stages of the current window so far (the first not timed)
        int timed = 0;               // of them timed
        int window = 0;              // timed stages of the last team window (the one-thread window's too)
        double wall_team = 0.0;      // [s] the team window's timed stages
        double wall_one = 0.0;       // [s] the one-thread window's
        bool one_faster = false;     // the last probe's verdict
        std::uint64_t settled_left = 0;  // stages until the next probe
        std::uint64_t on_one = 0;    // stages that could run in parallel and ran on one thread
    } team_probe_;
    std::vector<Switched> switched_;
    std::size_t n_switched_ = 0;
    std::size_t n_seam_terms_ = 0;
    double e_switch_pending_ = 0.0;  // [J] work the switching corrections do in the next step
    std::uint64_t n_given_up_ = 0;
    double e_given_up_ = 0.0;        // [J]
    // constrained DOFs, for the boundary work: force of the material on them (previous step)
    std::vector<std::uint32_t> constrained_;
    std::vector<double> constrained_fx_prev_, constrained_fy_prev_, constrained_t_prev_;
    std::vector<double> force_driver_prev_;  // [N] per driven body, x then y, flattened
    std::vector<double> absorber_prev_;      // [N] absorber force of the last step, x then y

    double time_ = 0.0;
    std::uint64_t steps_ = 0;
    double dt_ = 0.0;
    double dt_critical_ = 0.0;
    double margin_ = 0.0;
    double max_disp_since_build_ = 0.0;
    double wall_disp_since_build_ = 0.0;
    std::uint64_t rebuilds_ = 0;
    bool need_rebuild_ = true;
    // The threads of the last step: a rebuild outside a step (refresh) searches on as many.
    int search_threads_ = 1;
    // integrate() cleared the force sums for this step's force stage (prepare_force_stage)
    bool force_sums_cleared_ = false;
    // The last damping stage found every alpha 0 and wrote +0 to every damping term, and nothing
    // has had writable access to the bodies since (World::damping).
    bool damping_idle_ = false;
    bool bonds_broke_ = false;
    bool at_rest_ = false;  // force evaluation of the current configuration, no motion

    // energy bookkeeping not held by live contacts or bodies
    double e_retired_dashpot_ = 0.0, e_retired_slip_ = 0.0, e_retired_break_ = 0.0;
    double e_boundary_work_ = 0.0;  // [J] work done on the disks by walls, drivers, constraints
    double e_absorbed_ = 0.0;       // [J] taken by absorbers
    double e_initial_ = 0.0;        // [J] ledger total at the first step, for the guard
    const char* stage_ = nullptr;   // the scene stage running (set_stage), for the guards
    std::uint64_t stage_start_ = 0; // steps_ when it began
    bool e_initial_set_ = false;
};

}  // namespace demcal
