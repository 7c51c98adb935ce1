// ChildProcess's record of the runs it started (server/child_process.h): the server tells a stop
// signal from one of its own runs by it, also after the run has exited and been reaped.
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "server/child_process.h"

using demcal::server::ChildProcess;
using demcal::server::is_started_child;

TEST(ChildProcess, RemembersThePidsItStartedAfterTheyAreReaped) {
    const std::string out =
        (std::filesystem::temp_directory_path() / ("demcal_child_" + std::to_string(::getpid()) + ".out")).string();
    pid_t pid = -1;
    {
        ChildProcess child({"/bin/true"}, out);
        pid = child.pid();
        const auto status = child.wait();
        EXPECT_TRUE(status.exited && status.code == 0) << status.describe();
    }
    EXPECT_GT(pid, 0);
    EXPECT_TRUE(is_started_child(pid));  // reaped, gone from /proc, still known
    EXPECT_FALSE(is_started_child(::getpid()));
    EXPECT_FALSE(is_started_child(0));
    EXPECT_FALSE(is_started_child(-1));
    std::filesystem::remove(out);
}
