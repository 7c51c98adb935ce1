#include "server/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <system_error>

namespace demcal::server {

namespace {

// The pids of the last children started, for is_started_child (a ring: pids are reused only
// after the kernel's pid space wraps, far more than 4 096 runs later).
struct StartedChildren {
    std::mutex mutex;
    std::array<pid_t, 4096> ring{};
    std::size_t next = 0;
};

StartedChildren& started_children() {
    static StartedChildren s;
    return s;
}

void note_started_child(pid_t pid) {
    StartedChildren& s = started_children();
    std::lock_guard lock(s.mutex);
    s.ring[s.next++ % s.ring.size()] = pid;
}

}  // namespace

bool is_started_child(pid_t pid) {
    if (pid <= 0) return false;
    StartedChildren& s = started_children();
    std::lock_guard lock(s.mutex);
    return std::find(s.ring.begin(), s.ring.end(), pid) != s.ring.end();
}

std::string ExitStatus::describe() const {
    if (exited) return "exit code " + std::to_string(code);
    const char* name = sigabbrev_np(signal);
    return "signal " + std::to_string(signal) + (name ? std::string(" (SIG") + name + ")" : std::string());
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::string& stdout_path) {
    if (argv.empty()) throw std::invalid_argument("ChildProcess: empty argv");
    // Everything the child needs is prepared before fork: after it, only async-signal-safe calls.
    std::vector<char*> args;
    args.reserve(argv.size() + 1);
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);

    const int out_fd = ::open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    if (out_fd < 0) throw std::system_error(errno, std::generic_category(), "open " + stdout_path);
    const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    int pipe_fds[2];
    if (null_fd < 0 || ::pipe2(pipe_fds, O_CLOEXEC) != 0) {
        const int err = errno;
        ::close(out_fd);
        if (null_fd >= 0) ::close(null_fd);
        throw std::system_error(err, std::generic_category(), "pipe");
    }
    const pid_t parent = ::getpid();
    // Every signal is blocked across fork: a signal sent to the new child before it has exec'd
    // (a DELETE racing the start of its run) stays pending until the child has reset every
    // disposition to its default, so it can never run one of the server's handlers (which would
    // act on the server's inherited descriptors) — it just ends the child.
    sigset_t all, old;
    sigfillset(&all);
    ::pthread_sigmask(SIG_SETMASK, &all, &old);
    const pid_t pid = ::fork();
    if (pid != 0) ::pthread_sigmask(SIG_SETMASK, &old, nullptr);
    if (pid < 0) {
        const int err = errno;
        ::close(out_fd);
        ::close(null_fd);
        ::close(pipe_fds[0]);
        ::close(pipe_fds[1]);
        throw std::system_error(err, std::generic_category(), "fork");
    }
    if (pid == 0) {
        // Child.
        ::setpgid(0, 0);
        ::prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (::getppid() != parent) ::_exit(127);  // the server died before prctl took effect
        for (int sig = 1; sig < NSIG; ++sig) ::signal(sig, SIG_DFL);  // fails harmlessly for KILL/STOP
        sigset_t none;
        sigemptyset(&none);
        ::sigprocmask(SIG_SETMASK, &none, nullptr);
        ::dup2(null_fd, 0);
        ::dup2(out_fd, 1);
        ::dup2(pipe_fds[1], 2);
        ::close_range(3, ~0U, 0);  // sockets and DB handles must not leak into the run
        ::execv(args[0], args.data());
        static const char msg[] = "run failed: cannot execute the runner\n";
        [[maybe_unused]] auto n = ::write(2, msg, sizeof msg - 1);
        ::_exit(127);
    }
    pid_ = pid;
    note_started_child(pid);
    // Also from this side, so the group exists before signal_group() can be called (the child's
    // own setpgid may not have run yet); EACCES once the child has exec'd is harmless.
    ::setpgid(pid, pid);
    ::close(out_fd);
    ::close(null_fd);
    ::close(pipe_fds[1]);
    err_fd_ = pipe_fds[0];
}

ChildProcess::~ChildProcess() {
    if (!reaped_ && pid_ > 0) {
        ::kill(-pid_, SIGKILL);
        ::kill(pid_, SIGKILL);
        int st = 0;
        while (::waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
        }
    }
    if (err_fd_ >= 0) ::close(err_fd_);
}

bool ChildProcess::read_lines(std::chrono::milliseconds timeout, std::vector<std::string>& lines) {
    if (err_fd_ < 0) return false;
    pollfd p{err_fd_, POLLIN, 0};
    const int rc = ::poll(&p, 1, static_cast<int>(timeout.count()));
    if (rc < 0) return errno == EINTR;
    if (rc == 0) return true;
    char buf[4096];
    const ssize_t n = ::read(err_fd_, buf, sizeof buf);
    if (n < 0) return errno == EINTR || errno == EAGAIN;
    if (n == 0) {
        if (!partial_.empty()) lines.push_back(std::move(partial_));
        partial_.clear();
        ::close(err_fd_);
        err_fd_ = -1;
        return false;
    }
    partial_.append(buf, static_cast<std::size_t>(n));
    std::size_t start = 0;
    for (std::size_t nl; (nl = partial_.find('\n', start)) != std::string::npos; start = nl + 1)
        lines.push_back(partial_.substr(start, nl - start));
    partial_.erase(0, start);
    // A runaway line (no newline for 64 KiB) is cut so memory stays bounded.
    if (partial_.size() > 65536) {
        lines.push_back(partial_.substr(0, 65536));
        partial_.clear();
    }
    return true;
}

void ChildProcess::signal_group(int sig) {
    if (reaped_ || pid_ <= 0) return;
    if (::kill(-pid_, sig) != 0) ::kill(pid_, sig);
}

ExitStatus ChildProcess::wait() {
    ExitStatus s;
    if (reaped_) return s;
    int st = 0;
    pid_t r;
    while ((r = ::waitpid(pid_, &st, 0)) < 0 && errno == EINTR) {
    }
    reaped_ = true;
    if (r < 0) {
        s.exited = true;
        s.code = 127;
        return s;
    }
    if (WIFEXITED(st)) {
        s.exited = true;
        s.code = WEXITSTATUS(st);
    } else if (WIFSIGNALED(st)) {
        s.signal = WTERMSIG(st);
    }
    return s;
}

}  // namespace demcal::server
