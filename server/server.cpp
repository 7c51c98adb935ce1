#include "server/server.h"

#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/thread_pool.hpp>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <pthread.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "server/job_store.h"
#include "server/listener.h"
#include "server/openapi_doc.h"
#include "server/router.h"
#include "server/executor_local.h"
#include "server/executor_slurm.h"
#include "server/child_process.h"

namespace demcal::server {

namespace fs = std::filesystem;
namespace net = boost::asio;

namespace {

// The parent of `pid` from /proc (0 when it cannot be read).
pid_t parent_of(pid_t pid) {
    std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    std::getline(f, line);
    const auto close = line.rfind(')');
    if (close == std::string::npos) return 0;
    std::istringstream rest(line.substr(close + 2));
    char state = 0;
    long ppid = 0;
    rest >> state >> ppid;
    return static_cast<pid_t>(ppid);
}

// Waits for SIGINT/SIGTERM (blocked in every thread, so no handler ever runs anywhere — not in
// a child between fork and exec either) and returns the first one sent by the operator. A stop
// signal sent by this server or by one of its own runs is logged and ignored: only the operator
// stops the server (issue 15).
int wait_for_operator_stop(const sigset_t& set) {
    for (;;) {
        siginfo_t info{};
        const int sig = ::sigwaitinfo(&set, &info);
        if (sig < 0) continue;  // EINTR
        const pid_t self = ::getpid();
        const bool from_user = info.si_code == SI_USER || info.si_code == SI_TKILL || info.si_code == SI_QUEUE;
        if (from_user && info.si_pid != 0 &&
            (info.si_pid == self || is_started_child(info.si_pid) || parent_of(info.si_pid) == self)) {
            spdlog::error("signal {} from pid {} (this server or one of its runs) ignored", sig,
                          static_cast<long>(info.si_pid));
            continue;
        }
        return sig;
    }
}

}  // namespace

std::string default_runner_path() {
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    if (ec) return "demcal-run";
    const fs::path dir = self.parent_path();
    for (const fs::path& p : {dir / "demcal-run", dir.parent_path() / "runner" / "demcal-run"})
        if (fs::exists(p, ec)) return p.string();
    return (dir.parent_path() / "runner" / "demcal-run").string();
}

namespace {

std::unique_ptr<Executor> make_executor(const ServerOptions& opt, JobStore& store) {
    if (opt.executor == "slurm") {
        SlurmExecutorConfig sc;
        sc.runner = fs::absolute(opt.runner).string();
        sc.shared_dir = fs::absolute(opt.shared_dir.empty() ? opt.data_dir : opt.shared_dir).string();
        sc.partition = opt.slurm_partition;
        sc.account = opt.slurm_account;
        sc.time_limit = opt.slurm_time;
        sc.cpus_per_task = opt.slurm_cpus_per_task;
        sc.sbatch_args = opt.sbatch_args;
        sc.max_attempts = opt.max_attempts;
        sc.poll = opt.slurm_poll;
        spdlog::info("executor: slurm (shared dir {}, {} CPU(s) per run{}{})", sc.shared_dir, sc.cpus_per_task,
                     sc.partition.empty() ? "" : ", partition " + sc.partition,
                     sc.time_limit.empty() ? "" : ", time limit " + sc.time_limit);
        return std::make_unique<SlurmExecutor>(sc, store);
    }
    if (opt.executor != "local") throw std::invalid_argument("unknown executor '" + opt.executor + "'");
    if (const auto n = store.running_leaves_of(SlurmExecutor::owner).size())
        spdlog::warn("{} job(s) are running on Slurm; restart with --executor slurm to adopt them", n);
    LocalExecutorConfig wc;
    wc.runner = opt.runner;
    wc.data_dir = opt.data_dir;
    wc.workers = opt.workers;
    wc.threads_per_run =
        std::max(1, static_cast<int>(std::max(1u, std::thread::hardware_concurrency())) / opt.workers);
    wc.kill_grace = opt.kill_grace;
    wc.owner = "local:" + std::to_string(::getpid());
    return std::make_unique<LocalExecutor>(wc, store);
}

}  // namespace

// One function on purpose (about 100 lines): the server's objects are declared in the order
// they must be destroyed in reverse (store, executor, router, handler pool, HttpContext before
// the io_context whose sessions touch it, listener), and the shutdown sequence below relies on
// that order; split into helpers, the lifetimes would be spread over several scopes.
int run_server(ServerOptions opt) {
    std::signal(SIGPIPE, SIG_IGN);
    // Blocked before any thread starts, so every thread inherits the mask; one thread takes
    // them with sigwaitinfo (wait_for_operator_stop).
    sigset_t stop_signals;
    sigemptyset(&stop_signals);
    sigaddset(&stop_signals, SIGINT);
    sigaddset(&stop_signals, SIGTERM);
    ::pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
    if (opt.workers <= 0) opt.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (opt.runner.empty()) opt.runner = default_runner_path();
    const fs::path db_path = fs::absolute(opt.db);
    if (db_path.has_parent_path()) fs::create_directories(db_path.parent_path());
    if (opt.data_dir.empty()) opt.data_dir = (db_path.parent_path() / "data").string();

    JobStore store(db_path.string());
    const std::string integrity = store.integrity_check();
    if (integrity != "ok") spdlog::error("database integrity check: {}", integrity);
    const int requeued = store.recover_after_restart(opt.max_attempts);
    if (requeued > 0) spdlog::warn("{} job(s) were running when the server stopped; requeued", requeued);
    {
        // Job and result files of runs that died with the previous process.
        std::error_code ec;
        for (const auto& e : fs::directory_iterator(fs::path(opt.data_dir) / "jobs", ec)) fs::remove(e.path(), ec);
    }

    std::unique_ptr<Executor> executor = make_executor(opt, store);

    RouterConfig rc;
    rc.token = opt.token;
    rc.max_body = opt.max_body;
    rc.max_cost = opt.max_cost;
    rc.openapi_yaml = std::string(openapi_document());
    Router router(rc, store, *executor);

    net::thread_pool handlers(static_cast<std::size_t>(std::max(1, opt.handler_threads)));
    // Declared before the io_context: sessions destroyed with it still touch the context.
    HttpContext http{router, handlers, {}};
    http.limits.max_body = opt.max_body;
    http.limits.header_timeout = opt.header_timeout;
    net::io_context ioc(opt.io_threads);

    const auto endpoint = net::ip::tcp::endpoint(net::ip::make_address(opt.bind), opt.port);
    auto listener = std::make_shared<Listener>(ioc, endpoint, http);
    listener->run();
    spdlog::info("demcal-server listening on http://{}:{} (db {}, {}, runner {}{})", opt.bind, listener->port(),
                 db_path.string(),
                 opt.executor == "slurm" ? std::string("executor slurm") : std::to_string(opt.workers) + " worker(s)",
                 opt.runner, opt.token.empty() ? "" : ", token auth");
    if (!opt.port_file.empty()) {
        const std::string tmp = opt.port_file + ".tmp";
        std::ofstream(tmp) << listener->port() << '\n';
        fs::rename(tmp, opt.port_file);
    }

    executor->start();

    std::thread stopper;
    std::thread signal_waiter([&] {
        const int sig = wait_for_operator_stop(stop_signals);
        net::post(ioc, [&, sig] {
            spdlog::info("signal {}: shutting down", sig);
            http.draining = true;
            listener->stop();
            // Blocking steps run off the I/O threads so in-flight responses can still be written.
            stopper = std::thread([&] {
                executor->stop();
                const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
                while (http.in_flight.load() > 0 && std::chrono::steady_clock::now() < deadline)
                    std::this_thread::sleep_for(std::chrono::milliseconds(20));
                ioc.stop();
            });
        });
    });

    auto run_io = [&] {
        for (;;) {
            try {
                ioc.run();
                return;
            } catch (const std::exception& e) {
                spdlog::error("I/O thread: {}", e.what());
            }
        }
    };
    std::vector<std::thread> io;
    for (int i = 1; i < opt.io_threads; ++i) io.emplace_back(run_io);
    run_io();
    for (auto& t : io) t.join();
    signal_waiter.join();
    if (stopper.joinable()) stopper.join();
    handlers.join();
    executor->stop();
    store.checkpoint();
    spdlog::info("demcal-server stopped");
    return 0;
}

}  // namespace demcal::server
