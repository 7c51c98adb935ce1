#pragma once
// ChildProcess: one demcal-run process. fork + execv with an argv array (never a shell), stdin
// from /dev/null, stdout to a file, stderr through a pipe the worker reads line by line.
//
// The child gets its own process group (cancel signals the group) and PR_SET_PDEATHSIG(SIGKILL),
// so a server killed with SIGKILL takes its runs with it instead of leaving orphans that would
// race the requeued attempt. fork+exec rather than posix_spawn because posix_spawn cannot set the
// death signal; between fork and exec the child calls only async-signal-safe functions. All
// signals are blocked across fork and the child resets every disposition before unblocking, so a
// cancel racing the start never runs a server handler in the child (issue 15).

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace demcal::server {

struct ExitStatus {
    bool exited = false;  // normal exit (code valid) vs killed by a signal
    int code = 0;
    int signal = 0;
    std::string describe() const;  // "exit code 1" / "signal 11 (SIGSEGV)"
};

// True when `pid` is one this process started as a ChildProcess (of the last 4 096): the server
// ignores a stop signal from its own runs (issue 15), and a run that signals and exits at once is
// often reaped before /proc could name its parent.
bool is_started_child(pid_t pid);

class ChildProcess {
public:
    // argv[0] is the program path. Throws std::system_error when the process cannot be started.
    ChildProcess(const std::vector<std::string>& argv, const std::string& stdout_path);
    ~ChildProcess();  // a child still running is killed (SIGKILL to its group) and reaped
    ChildProcess(const ChildProcess&) = delete;
    ChildProcess& operator=(const ChildProcess&) = delete;

    pid_t pid() const { return pid_; }

    // Waits up to `timeout` for stderr output and appends the complete lines read. Returns false
    // once stderr reached end of file (the child exited or closed it).
    bool read_lines(std::chrono::milliseconds timeout, std::vector<std::string>& lines);

    // Sends a signal to the child's process group (no-op after wait()).
    void signal_group(int sig);

    // Blocks until the child exits and reaps it.
    ExitStatus wait();

private:
    pid_t pid_ = -1;
    int err_fd_ = -1;
    bool reaped_ = false;
    std::string partial_;  // an incomplete stderr line
};

}  // namespace demcal::server
