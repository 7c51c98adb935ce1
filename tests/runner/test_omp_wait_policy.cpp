// runner/omp_wait_policy.h: the program re-executes itself with OMP_WAIT_POLICY=passive unless
// the user chose a policy. The test forks a child that calls it with this test binary's own path
// and a filter selecting the probe below; the re-executed probe reports the policy it sees in its
// exit code.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "runner/omp_wait_policy.h"

namespace {

constexpr int probe_saw_passive = 42;
constexpr int probe_saw_other = 43;
constexpr int returned_without_exec = 7;

// Runs use_passive_omp_wait in a child with the given OMP_WAIT_POLICY (null = unset); returns the
// child's exit code.
int child_exit_code(const char* policy) {
    const pid_t pid = fork();
    if (pid == 0) {
        if (policy)
            setenv("OMP_WAIT_POLICY", policy, 1);
        else
            unsetenv("OMP_WAIT_POLICY");
        unsetenv("GOMP_SPINCOUNT");
        setenv("DEMCAL_WAIT_POLICY_PROBE", "1", 1);
        std::string self = "/proc/self/exe", filter = "--gtest_filter=OmpWaitPolicy.Probe";
        char* argv[] = {self.data(), filter.data(), nullptr};
        demcal::use_passive_omp_wait(argv);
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
    const char* p = std::getenv("OMP_WAIT_POLICY");
    _exit(p && std::string(p) == "passive" ? probe_saw_passive : probe_saw_other);
}

TEST(OmpWaitPolicy, UnsetPolicyBecomesPassiveAfterReexec) {
    EXPECT_EQ(child_exit_code(nullptr), probe_saw_passive);
}

TEST(OmpWaitPolicy, UsersPolicyIsKeptWithoutReexec) {
    EXPECT_EQ(child_exit_code("active"), returned_without_exec);
}
