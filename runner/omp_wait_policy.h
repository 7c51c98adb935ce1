#pragma once
// Passive OpenMP waiting for the programs that run the engine (demcal-run, the benchmarks).
//
// Why: libgomp's default lets a thread that reaches a barrier first spin for ~300 000 iterations
// before it sleeps. On a machine whose other core is busy, a 2-thread run then has three runnable
// threads on two cores, and every one of the step's barriers can wait for a whole scheduler time
// slice: a 2-thread UCS run was 20x slower than a 1-thread one (issue 12). With passive waiting a
// waiting thread sleeps at once and gives its core back; on an idle machine it costs a futex
// wake-up per barrier (microseconds, against a step of tens of microseconds or more).
// How: libgomp reads OMP_WAIT_POLICY once, in its load-time constructor, before main() runs, so
// setting it in main() is too late; the program sets it and re-executes itself (same pid, same
// arguments). A user's own OMP_WAIT_POLICY or GOMP_SPINCOUNT is kept as it is.
// Rejected: omp_set_dynamic (libgomp sizes teams from the 1-minute load average, far too slow to
// follow a neighbour's load). A short spin instead (GOMP_SPINCOUNT=100 or 1000, about 3 or 30 us
// here): idle, the 10 k lattice on 2 threads ran 3.5e7 p-steps/s against 2.9-3.0e7 passive, and
// the paper's UCS 32 s against 40 s when the VM's two cores were close; but with the other core
// busy 2 threads took 1.27-1.33x the 1-thread time (passive: 1.06-1.13), over issue 12's 1.2.

#include <unistd.h>

#include <cstdlib>

namespace demcal {

inline void use_passive_omp_wait(char** argv) {
    if (std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("GOMP_SPINCOUNT") != nullptr)
        return;
    if (setenv("OMP_WAIT_POLICY", "passive", 1) != 0) return;
    execv("/proc/self/exe", argv);
    // exec failed (no /proc): carry on with the default policy; results are the same either way.
}

}  // namespace demcal
