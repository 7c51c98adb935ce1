// runner/omp_wait_policy.h: the program re-executes itself with a short GOMP_SPINCOUNT unless
// the user chose a policy or a spin count. The test forks a child that calls it with this test binary's own path
// and a filter selecting the probe below; the re-executed probe reports the policy it sees in its
// exit code.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "runner/omp_wait_policy.h"

namespace {

constexpr int probe_saw_short_spin = 42;
constexpr int probe_saw_other = 43;
constexpr int returned_without_exec = 7;

// Runs use_short_omp_spin in a child with the given OMP_WAIT_POLICY and GOMP_SPINCOUNT (null =
// unset); returns the child's exit code.
int child_exit_code(const char* policy, const char* spin = nullptr) {
    const pid_t pid = fork();
    if (pid == 0) {
        if (policy)
            setenv("OMP_WAIT_POLICY", policy, 1);
        else
            unsetenv("OMP_WAIT_POLICY");
        if (spin)
            setenv("GOMP_SPINCOUNT", spin, 1);
        else
            unsetenv("GOMP_SPINCOUNT");
        setenv("DEMCAL_WAIT_POLICY_PROBE", "1", 1);
        std::string self = "/proc/self/exe", filter = "--gtest_filter=OmpWaitPolicy.Probe";
        char* argv[] = {self.data(), filter.data(), nullptr};
        demcal::use_short_omp_spin(argv);
        _exit(returned_without_exec);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

// Only meaningful when re-executed by the tests below; a plain run skips it.
TEST(OmpWaitPolicy, Probe) {
    if (!std::getenv("DEMCAL_WAIT_POLICY_PROBE"))
        GTEST_SKIP() << "run by the other OmpWaitPolicy tests";
    const char* spin = std::getenv("GOMP_SPINCOUNT");
    const bool no_policy = std::getenv("OMP_WAIT_POLICY") == nullptr;
    _exit(no_policy && spin && std::string(spin) == demcal::omp_spin_iterations ? probe_saw_short_spin
                                                                                : probe_saw_other);
}

TEST(OmpWaitPolicy, UnsetPolicyBecomesAShortSpinAfterReexec) {
    EXPECT_EQ(child_exit_code(nullptr), probe_saw_short_spin);
}

TEST(OmpWaitPolicy, UsersPolicyIsKeptWithoutReexec) {
    EXPECT_EQ(child_exit_code("active"), returned_without_exec);
    EXPECT_EQ(child_exit_code(nullptr, "20000"), returned_without_exec);
}
