// JobStore on a temporary file: schema version, claim atomicity, fencing, requeue after a crash,
// dismiss semantics, paging, composites, transactions.

#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <thread>

#include "io/failure_class.h"
#include "server/job_store.h"
#include "server/run_output.h"
#include "server/sqlite.h"
#include "tests/server/server_process.h"

using namespace demcal::server;

namespace {

NewJob leaf(const std::string& process = "custom") { return NewJob{process, "{}", false, 1.0, std::nullopt, -1}; }

struct StoreTest : ::testing::Test {
    demcal::test::TempDir dir;
    std::string path = dir.str("jobs.db");
};

}  // namespace

TEST_F(StoreTest, SchemaVersionedWithUserVersionAndWal) {
    JobStore store(path);
    EXPECT_EQ(store.user_version(), JobStore::schema_version);
    EXPECT_EQ(store.integrity_check(), "ok");
    Database db(path);
    Statement s(db, "PRAGMA journal_mode");
    ASSERT_TRUE(s.step());
    EXPECT_EQ(s.text(0), "wal");
}

TEST_F(StoreTest, RefusesNewerSchema) {
    { JobStore store(path); }
    {
        Database db(path);
        db.exec("PRAGMA user_version = 99");
    }
    EXPECT_THROW(JobStore store(path), std::runtime_error);
}

TEST_F(StoreTest, ReopenKeepsJobs) {
    std::string id;
    {
        JobStore store(path);
        id = store.insert(leaf());
    }
    JobStore store(path);
    auto rec = store.get(id);
    ASSERT_TRUE(rec);
    EXPECT_EQ(rec->status, JobStatus::accepted);
    EXPECT_EQ(rec->process_id, "custom");
}

TEST_F(StoreTest, TransactionRollsBackUnlessCommitted) {
    JobStore store(path);
    Database db(path);
    db.exec("PRAGMA busy_timeout = 2000");
    {
        Transaction tx(db);
        db.exec("INSERT INTO jobs (id, process_id, status, inputs, created, updated)"
                " VALUES ('x', 'custom', 'accepted', '{}', 'now', 'now')");
    }  // no commit
    EXPECT_FALSE(store.get("x"));
    {
        Transaction tx(db);
        db.exec("INSERT INTO jobs (id, process_id, status, inputs, created, updated)"
                " VALUES ('y', 'custom', 'accepted', '{}', 'now', 'now')");
        tx.commit();
    }
    EXPECT_TRUE(store.get("y"));
}

TEST_F(StoreTest, ClaimIsAtomicAcrossThreadsAndConnections) {
    constexpr int jobs = 200;
    JobStore store(path);
    for (int i = 0; i < jobs; ++i) store.insert(leaf());
    JobStore other(path);  // a second connection pair, as a second process would have
    std::mutex m;
    std::multiset<std::string> claimed;
    std::vector<std::thread> threads;
    for (int t = 0; t < 6; ++t) {
        threads.emplace_back([&, t] {
            JobStore& s = t % 2 ? store : other;
            while (auto c = s.claim_next(std::to_string(t))) {
                std::lock_guard lock(m);
                claimed.insert(c->id);
            }
        });
    }
    for (auto& t : threads) t.join();
    EXPECT_EQ(claimed.size(), static_cast<std::size_t>(jobs));
    EXPECT_EQ(std::set<std::string>(claimed.begin(), claimed.end()).size(), static_cast<std::size_t>(jobs));
}

TEST_F(StoreTest, ClaimsOldestFirstAndCountsAttempts) {
    JobStore store(path);
    const auto a = store.insert(leaf());
    const auto b = store.insert(leaf());
    auto c1 = store.claim_next("w");
    ASSERT_TRUE(c1);
    EXPECT_EQ(c1->id, a);
    EXPECT_EQ(c1->attempt, 1);
    auto rec = store.get(a);
    EXPECT_EQ(rec->status, JobStatus::running);
    EXPECT_TRUE(rec->started);
    EXPECT_EQ(store.claim_next("w")->id, b);
    EXPECT_FALSE(store.claim_next("w"));
}

TEST_F(StoreTest, FencedWritesIgnoreStaleAttempts) {
    JobStore store(path);
    const auto id = store.insert(leaf());
    auto c = store.claim_next("w");
    EXPECT_TRUE(store.update_progress(id, c->attempt, 40, "step 4"));
    EXPECT_FALSE(store.finish_success(id, c->attempt + 1, "{}"));  // not this attempt
    EXPECT_TRUE(store.finish_success(id, c->attempt, R"({"x":1})"));
    EXPECT_FALSE(store.finish_failure(id, c->attempt, "late"));  // already final
    auto rec = store.get(id);
    EXPECT_EQ(rec->status, JobStatus::successful);
    EXPECT_EQ(rec->progress, 100);
    EXPECT_TRUE(rec->finished);
    EXPECT_EQ(store.result(id).value(), R"({"x":1})");
}

TEST_F(StoreTest, RecoverRequeuesRunningKeepingAttempts) {
    std::string running, done;
    {
        JobStore store(path);
        running = store.insert(leaf());
        done = store.insert(leaf());
        store.claim_next("w");
        auto d = store.claim_next("w");
        store.finish_success(done, d->attempt, "{}");
    }  // "crash": running stays running
    JobStore store(path);
    EXPECT_EQ(store.recover_after_restart(3), 1);
    auto rec = store.get(running);
    EXPECT_EQ(rec->status, JobStatus::accepted);
    EXPECT_EQ(rec->attempt, 1);
    EXPECT_EQ(store.get(done)->status, JobStatus::successful);
    auto again = store.claim_next("w");
    EXPECT_EQ(again->id, running);
    EXPECT_EQ(again->attempt, 2);
}

TEST_F(StoreTest, RecoverFailsJobsOutOfAttempts) {
    JobStore store(path);
    const auto id = store.insert(leaf());
    for (int i = 0; i < 3; ++i) {
        store.claim_next("w");
        store.recover_after_restart(3);
    }
    auto rec = store.get(id);
    EXPECT_EQ(rec->status, JobStatus::failed);
    EXPECT_NE(rec->message.find("server restarted"), std::string::npos);
}

TEST_F(StoreTest, DismissCancelsThenRemoves) {
    JobStore store(path);
    const auto id = store.insert(leaf());
    auto c = store.claim_next("w");
    auto out = store.dismiss(id);
    EXPECT_EQ(out.kind, DismissOutcome::Kind::dismissed);
    EXPECT_EQ(out.running_ids, std::vector<std::string>{id});
    EXPECT_EQ(out.record->status, JobStatus::dismissed);
    EXPECT_FALSE(store.finish_success(id, c->attempt, "{}"));  // the run's late result is ignored
    auto removed = store.dismiss(id);
    EXPECT_EQ(removed.kind, DismissOutcome::Kind::removed);
    EXPECT_FALSE(store.get(id));
    EXPECT_EQ(store.dismiss(id).kind, DismissOutcome::Kind::not_found);
}

TEST_F(StoreTest, ListNewestFirstWithFiltersAndCursor) {
    JobStore store(path);
    std::vector<std::string> ids;
    for (int i = 0; i < 7; ++i) ids.push_back(store.insert(leaf(i % 2 ? "ucs" : "custom")));
    ListQuery q;
    q.limit = 3;
    auto p1 = store.list(q);
    ASSERT_EQ(p1.jobs.size(), 3u);
    EXPECT_EQ(p1.jobs[0].id, ids[6]);
    ASSERT_TRUE(p1.next_cursor);
    q.before_seq = p1.next_cursor;
    auto p2 = store.list(q);
    EXPECT_EQ(p2.jobs[0].id, ids[3]);
    q.before_seq = p2.next_cursor;
    auto p3 = store.list(q);
    EXPECT_EQ(p3.jobs.size(), 1u);
    EXPECT_FALSE(p3.next_cursor);
    ListQuery f;
    f.process_id = "ucs";
    EXPECT_EQ(store.list(f).jobs.size(), 3u);
    f.statuses = {JobStatus::running};
    EXPECT_EQ(store.list(f).jobs.size(), 0u);
}

TEST_F(StoreTest, CompositeStepFailureAndDismissReachChildren) {
    JobStore store(path);
    NewJob parent{"sweep", "{}", true, 0.0, std::nullopt, -1};
    const auto pid = store.insert(parent);
    auto c = store.claim_next("w");
    ASSERT_TRUE(c->composite);
    std::vector<NewJob> kids;
    for (int i = 0; i < 3; ++i) kids.push_back(NewJob{"wave", "{}", false, 1.0, pid, i});
    EXPECT_TRUE(store.composite_step(pid, kids, std::string(R"({"rows":[]})"), 0, "children 0/3 done"));
    auto rec = store.get(pid);
    EXPECT_EQ(rec->children_total, 3);
    EXPECT_EQ(rec->children_done, 0);
    EXPECT_TRUE(rec->has_partial);
    auto children = store.children(pid);
    ASSERT_EQ(children.size(), 3u);
    EXPECT_EQ(children[2].child_index, 2);
    store.claim_next("w");  // child 0 running
    auto out = store.dismiss(pid);
    EXPECT_EQ(out.kind, DismissOutcome::Kind::dismissed);
    EXPECT_EQ(out.running_ids.size(), 1u);
    for (const auto& k : store.children(pid)) EXPECT_EQ(k.status, JobStatus::dismissed);
    EXPECT_FALSE(store.composite_step(pid, kids, std::nullopt, 0, "late"));  // parent final: nothing added
    EXPECT_EQ(store.children(pid).size(), 3u);
    store.dismiss(pid);  // remove: children go with it
    EXPECT_TRUE(store.children(pid).empty());
}

// Issue 15: after a crash the requeued job retries at the back, behind jobs not yet run.
TEST_F(StoreTest, RequeuedJobRetriesBehindFreshJobs) {
    JobStore store(path);
    const std::string a = store.insert(leaf());
    const std::string b = store.insert(leaf());
    ASSERT_EQ(store.claim_next("w")->id, a);
    EXPECT_EQ(store.recover_after_restart(3), 1);  // the server died while a ran
    EXPECT_EQ(store.claim_next("w")->id, b);
    const auto again = store.claim_next("w");
    ASSERT_TRUE(again);
    EXPECT_EQ(again->id, a);
    EXPECT_EQ(again->attempt, 2);
}

// Issue 16: job statuses and failure classes are enums with one table each; the spelling is
// the stored and served one (OGC API - Processes 1.0; the runner's "<class>: " prefixes).
TEST(StatusTables, RoundTripWithTheStoredSpelling) {
    const std::vector<std::string> ogc = {"accepted", "running", "successful", "failed", "dismissed"};
    for (std::size_t k = 0; k < ogc.size(); ++k) {
        const auto s = static_cast<JobStatus>(k);
        EXPECT_EQ(std::string(to_string(s)), ogc[k]);
        EXPECT_EQ(parse_status(ogc[k]), s);
    }
    EXPECT_FALSE(parse_status("succeeded"));
    using demcal::io::FailureClass;
    for (FailureClass c : {FailureClass::invalid_input, FailureClass::run_failed, FailureClass::server_error})
        EXPECT_EQ(demcal::io::failure_class_of(demcal::io::failure_message(c, "why")), c);
    EXPECT_EQ(demcal::io::failure_message(FailureClass::invalid_input, "/x: bad"), "invalid input: /x: bad");
    EXPECT_EQ(demcal::io::failure_message(FailureClass::run_failed, "boom"), "run failed: boom");
    EXPECT_FALSE(demcal::io::failure_class_of("invalid inputs everywhere"));
    EXPECT_EQ(explain_failure({"run failed: the verdict", "a later free-text line"}), "run failed: the verdict");
    EXPECT_EQ(explain_failure({"only free text"}), "only free text");
}
