#pragma once
// Short OpenMP spinning for the programs that run the engine (demcal-run, the benchmarks).
//
// Why: libgomp's default lets a thread that reaches a barrier first spin for 300 000 iterations
// (8 ms on this machine, more than a scheduler time slice) before it sleeps. On a machine whose
// other core is busy, a 2-thread run then has three runnable threads on two cores, and every one
// of the step's barriers can wait for a whole time slice: a 2-thread UCS run was 20x slower
// than a 1-thread one (issue 12). Passive waiting (no spin at all) cured that but cost a futex
// wake-up per region on an idle machine, which made a second thread a loss below some 8 000
// contacts (the 1 646-disk UCS: 50 s on 2 passive threads against 40 s on one). A spin of
// spin_iterations (about 30 us here: one pause per iteration, ~28 ns each) covers the serial
// gaps of a small model's step and still gives the core back long before a time slice ends;
// the force stage's team probe (World) drops to one thread when the team is slower anyway.
// How: libgomp reads GOMP_SPINCOUNT once, in its load-time constructor, before main() runs, so
// setting it in main() is too late; the program sets it and re-executes itself (same pid, same
// arguments). A user's own OMP_WAIT_POLICY or GOMP_SPINCOUNT is kept as it is.
// Rejected: omp_set_dynamic (libgomp sizes teams from the 1-minute load average, far too slow to
// follow a neighbour's load).

#include <unistd.h>

#include <cstdlib>

namespace demcal {

inline constexpr const char* omp_spin_iterations = "1000";

inline void use_short_omp_spin(char** argv) {
    if (std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("GOMP_SPINCOUNT") != nullptr)
        return;
    if (setenv("GOMP_SPINCOUNT", omp_spin_iterations, 1) != 0) return;
    execv("/proc/self/exe", argv);
    // exec failed (no /proc): carry on with the default policy; results are the same either way.
}

}  // namespace demcal
