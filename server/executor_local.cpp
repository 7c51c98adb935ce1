#include "server/executor_local.h"

#include <signal.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/failure_class.h"
#include "io/job.h"
#include "server/child_process.h"
#include "server/run_output.h"

namespace demcal::server {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

LocalExecutor::LocalExecutor(LocalExecutorConfig config, JobStore& store)
    : config_(std::move(config)), store_(store), scheduler_(store, *this) {
    config_.workers = std::max(1, config_.workers);
    slots_.resize(static_cast<std::size_t>(config_.workers));
    fs::create_directories(fs::path(config_.data_dir) / "jobs");
    fs::create_directories(fs::path(config_.data_dir) / "cache");
}

LocalExecutor::~LocalExecutor() { stop(); }

void LocalExecutor::start() {
    scheduler_.resume_all();
    for (int i = 0; i < config_.workers; ++i) threads_.emplace_back([this, i] { loop(i); });
}

void LocalExecutor::stop() {
    {
        std::lock_guard lock(mutex_);
        if (stopping_ && threads_.empty()) return;
        stopping_ = true;
        for (auto& s : slots_)
            if (s.child) s.child->signal_group(SIGTERM);
    }
    cv_.notify_all();
    for (auto& t : threads_)
        if (t.joinable()) t.join();
    threads_.clear();
}

void LocalExecutor::notify_work() {
    {
        std::lock_guard lock(mutex_);
        ++work_seq_;
    }
    cv_.notify_all();
}

void LocalExecutor::cancel(const std::vector<std::string>& job_ids) {
    std::lock_guard lock(mutex_);
    for (auto& s : slots_) {
        if (s.job_id.empty() || std::find(job_ids.begin(), job_ids.end(), s.job_id) == job_ids.end()) continue;
        s.cancel = true;
        if (s.child) s.child->signal_group(SIGTERM);
    }
}

int LocalExecutor::busy_workers() {
    std::lock_guard lock(mutex_);
    return static_cast<int>(std::count_if(slots_.begin(), slots_.end(), [](const Slot& s) { return !s.job_id.empty(); }));
}

void LocalExecutor::loop(int index) {
    const std::string owner = config_.owner + "/" + std::to_string(index);
    while (true) {
        std::uint64_t seen = 0;
        {
            std::lock_guard lock(mutex_);
            if (stopping_) return;
            seen = work_seq_;
        }
        std::optional<ClaimedJob> job;
        try {
            job = store_.claim_next(owner);
        } catch (const std::exception& e) {
            spdlog::error("worker {}: claim failed: {}", index, e.what());
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
            continue;
        }
        if (!job) {
            std::unique_lock lock(mutex_);
            cv_.wait_for(lock, std::chrono::seconds(1), [&] { return stopping_ || work_seq_ != seen; });
            continue;
        }
        try {
            if (job->composite) {
                spdlog::info("job {} started: {} (composite, attempt {})", job->id, job->process_id, job->attempt);
                scheduler_.advance(job->id);
                continue;
            }
            run_leaf(*job, index);
            if (job->parent_id) scheduler_.advance(*job->parent_id);
        } catch (const std::exception& e) {
            spdlog::error("job {}: worker error: {}", job->id, e.what());
            try {
                store_.finish_failure(job->id, job->attempt, io::failure_message(io::FailureClass::server_error, e.what()));
            } catch (const std::exception&) {
            }
        }
    }
}

// ---- a leaf run, in stages: write the job file, start the runner, watch it, record the outcome

namespace {

// The job file demcal-run reads and the file its stdout (the result) goes to; both removed when
// the run is over, whatever the outcome.
struct RunFiles {
    fs::path job, out;
    RunFiles(const fs::path& dir, const std::string& id) : job(dir / (id + ".json")), out(dir / (id + ".out")) {}
    RunFiles(const RunFiles&) = delete;
    RunFiles& operator=(const RunFiles&) = delete;
    ~RunFiles() {
        std::error_code ec;
        fs::remove(job, ec);
        fs::remove(out, ec);
    }
};

void write_job_file(const ClaimedJob& job, const fs::path& file) {
    std::ofstream f(file, std::ios::trunc);
    f << json{{"scene", job.process_id}, {"params", json::parse(job.inputs)}}.dump() << '\n';
    if (!f) throw std::runtime_error("cannot write " + file.string());
}

std::string read_text(const fs::path& file) {
    std::ifstream f(file);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

// Why a run that did not exit 0 failed: the runner's own verdict, else the exit or the signal.
std::string failure_of(const ExitStatus& status, const std::deque<std::string>& log_tail) {
    std::string message = explain_failure(log_tail);
    if (!status.exited) {
        std::string why = "runner killed by " + status.describe();
        if (status.signal == SIGKILL) why += " (out of memory?)";
        return io::failure_message(io::FailureClass::run_failed, message.empty() ? why : why + "; last output: " + message);
    }
    return message.empty() ? io::failure_message(io::FailureClass::run_failed, "runner " + status.describe()) : message;
}

}  // namespace

void LocalExecutor::run_leaf(const ClaimedJob& job, int index) {
    const auto t0 = Clock::now();
    spdlog::info("job {} started: {} (worker {}, attempt {})", job.id, job.process_id, index, job.attempt);
    const RunFiles files(fs::path(config_.data_dir) / "jobs", job.id);
    write_job_file(job, files.job);
    std::unique_ptr<ChildProcess> child = start_runner(job, files.job.string(), files.out.string());
    if (!child) return;
    attach(index, job.id, child.get());
    const Watch watch = watch_run(job, index, *child);
    const ExitStatus status = child->wait();
    detach(index);
    child.reset();
    record_outcome(job, watch, status, files.out.string(), std::chrono::duration<double>(Clock::now() - t0).count());
}

std::unique_ptr<ChildProcess> LocalExecutor::start_runner(const ClaimedJob& job, const std::string& job_file,
                                                          const std::string& out_file) {
    try {
        return std::make_unique<ChildProcess>(
            std::vector<std::string>{config_.runner, job_file, "--progress", "--threads",
                                     std::to_string(std::max(1, config_.threads_per_run)), "--cache-dir",
                                     (fs::path(config_.data_dir) / "cache").string()},
            out_file);
    } catch (const std::exception& e) {
        store_.finish_failure(job.id, job.attempt,
                              io::failure_message(io::FailureClass::server_error,
                                                  std::string("cannot start the runner: ") + e.what()));
        return nullptr;
    }
}

void LocalExecutor::attach(int index, const std::string& job_id, ChildProcess* child) {
    std::lock_guard lock(mutex_);
    Slot& slot = slots_[static_cast<std::size_t>(index)];
    slot.job_id = job_id;
    slot.child = child;
    slot.cancel = false;
    if (stopping_) child->signal_group(SIGTERM);
}

void LocalExecutor::detach(int index) {
    std::lock_guard lock(mutex_);
    Slot& slot = slots_[static_cast<std::size_t>(index)];
    slot.child = nullptr;
    slot.job_id.clear();
    slot.cancel = false;
}

// Until the runner exits: its progress lines go to the DB (at most twice a second), its other
// stderr lines to the log tail; a dismissal (pushed through the slot or found in the DB every
// 300 ms) or a shutdown sends SIGTERM, then SIGKILL after the grace.
LocalExecutor::Watch LocalExecutor::watch_run(const ClaimedJob& job, int index, ChildProcess& child) {
    Watch w;
    int pending_progress = -1;  // -1: nothing new to write
    std::string pending_message;
    auto last_write = Clock::now() - std::chrono::seconds(1);
    auto last_check = Clock::now();
    std::optional<Clock::time_point> term_at;
    bool killed = false;
    std::vector<std::string> lines;
    for (bool alive = true; alive;) {
        lines.clear();
        alive = child.read_lines(std::chrono::milliseconds(100), lines);
        for (auto& line : lines) {
            if (auto p = parse_progress_line(line)) {
                pending_progress = p->percent;
                if (p->message) pending_message = *p->message;
                continue;
            }
            spdlog::debug("job {}: {}", job.id, line);
            w.log_tail.push_back(std::move(line));
            if (w.log_tail.size() > 8) w.log_tail.pop_front();
        }
        const auto now = Clock::now();
        if (pending_progress >= 0 && now - last_write >= std::chrono::milliseconds(500) && !term_at) {
            if (!store_.update_progress(job.id, job.attempt, pending_progress, pending_message)) w.dismissed = true;
            pending_progress = -1;
            last_write = now;
        }
        if (now - last_check >= std::chrono::milliseconds(300) && !term_at) {
            int attempt = 0;
            if (store_.status_of(job.id, &attempt) != JobStatus::running || attempt != job.attempt) w.dismissed = true;
            last_check = now;
        }
        {
            std::lock_guard lock(mutex_);
            w.dismissed = w.dismissed || slots_[static_cast<std::size_t>(index)].cancel;
            w.shutdown = stopping_;
        }
        if ((w.dismissed || w.shutdown) && !term_at) {
            child.signal_group(SIGTERM);
            term_at = now;
        }
        if (term_at && !killed && now - *term_at >= config_.kill_grace) {
            child.signal_group(SIGKILL);
            killed = true;
        }
    }
    return w;
}

void LocalExecutor::record_outcome(const ClaimedJob& job, const Watch& watch, const ExitStatus& status,
                                   const std::string& out_file, double secs) {
    if (watch.dismissed) {
        spdlog::info("job {} stopped after dismissal ({}, {:.2f} s)", job.id, status.describe(), secs);
    } else if (watch.shutdown) {
        if (store_.requeue(job.id, job.attempt, "requeued: the server shut down during the run"))
            spdlog::info("job {} requeued (server shutting down)", job.id);
    } else if (status.exited && status.code == 0) {
        record_result(job, read_text(out_file), secs);
    } else {
        const std::string message = failure_of(status, watch.log_tail);
        store_.finish_failure(job.id, job.attempt, message);
        spdlog::warn("job {} failed ({}): {}", job.id, status.describe(), message);
    }
}

void LocalExecutor::record_result(const ClaimedJob& job, const std::string& text, double secs) {
    json result;
    try {
        result = io::parse_json_capped(text, 512);
    } catch (const std::exception&) {
        store_.finish_failure(job.id, job.attempt,
                              io::failure_message(io::FailureClass::run_failed,
                                                  "the runner exited 0 without a valid result JSON"));
        spdlog::warn("job {} failed: no valid result JSON", job.id);
        return;
    }
    if (result.is_object() && result.contains("provenance") && result["provenance"].is_object())
        result["provenance"]["job_id"] = job.id;  // the runner does not know it
    if (auto bad = io::first_non_finite(result)) {
        store_.finish_failure(job.id, job.attempt,
                              io::failure_message(io::FailureClass::run_failed,
                                                  "the result holds a non-finite number at " + *bad));
        return;
    }
    if (store_.finish_success(job.id, job.attempt, result.dump()))
        spdlog::info("job {} successful ({:.2f} s)", job.id, secs);
}

}  // namespace demcal::server
