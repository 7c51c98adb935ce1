// demcal-run as a user meets it: exit codes and one readable line per bad input; identical
// output for identical input (minus wall time).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include <unistd.h>

namespace {

struct Outcome {
    int exit_code;
    std::string out;
    std::string err;
};

Outcome run(const std::string& job_json, const std::string& extra = "") {
    // unique names: ctest runs these tests in parallel processes
    static int counter = 0;
    const std::string stem = ::testing::TempDir() + "/demcal_run_" + std::to_string(getpid()) + "_" +
                             std::to_string(counter++);
    const std::string in = stem + "_job.json", err = stem + "_err.txt";
    std::ofstream(in) << job_json;
    const std::string cmd = std::string(DEMCAL_BINARY_DIR) + "/runner/demcal-run " + extra + " " + in + " 2>" + err;
    Outcome o{};
    FILE* p = popen(cmd.c_str(), "r");
    std::array<char, 4096> buf{};
    while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) o.out.append(buf.data(), n);
    const int status = pclose(p);
    o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream e(err);
    o.err.assign(std::istreambuf_iterator<char>(e), {});
    return o;
}

std::string two_disks(const std::string& disk0_extra = "", const std::string& contact = "") {
    return R"({"scene": "custom", "params": {"model": "linear", "contact": {"emod": 1e8)" + contact +
           R"(}, "disks": [{"x": 0, "radius": 0.01)" + disk0_extra +
           R"(, "vx": 1}, {"x": 0.0205, "radius": 0.01, "vx": -1}], "steps": 300, "record": {"interval": 50}}})";
}

int lines(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

}  // namespace

TEST(DemcalRun, RunsAndReportsJson) {
    const Outcome o = run(two_disks());
    ASSERT_EQ(o.exit_code, 0) << o.err;
    const auto r = nlohmann::json::parse(o.out);
    EXPECT_EQ(r["scene"], "custom");
    EXPECT_EQ(r["steps"], 300);
    EXPECT_TRUE(r["provenance"].contains("git_revision"));
    EXPECT_EQ(r["provenance"]["params"]["contact"]["emod"], 1e8);
}

// The provenance names the commit the binary was built from, not the one its build directory
// was configured at (an incremental build after a commit used to keep the old revision).
TEST(DemcalRun, ProvenanceNamesTheCommitTheBinaryWasBuiltFrom) {
    const std::string cmd = std::string("git -C ") + DEMCAL_SOURCE_DIR + " rev-parse --short=12 HEAD 2>/dev/null";
    std::string head;
    FILE* p = popen(cmd.c_str(), "r");
    std::array<char, 64> buf{};
    while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) head.append(buf.data(), n);
    if (pclose(p) != 0 || head.empty()) GTEST_SKIP() << "the sources are not a git checkout";
    head.erase(head.find_last_not_of("\n") + 1);
    const Outcome o = run(two_disks());
    ASSERT_EQ(o.exit_code, 0) << o.err;
    const std::string rev = nlohmann::json::parse(o.out)["provenance"]["git_revision"];
    // "<hash>" or "<hash>-dirty" (tracked files differed from HEAD when it was built)
    EXPECT_EQ(rev.substr(0, rev.find('-')), head) << "rebuild after a commit: the binary says " << rev;
}

TEST(DemcalRun, SameInputGivesIdenticalResultApartFromWallTime) {
    Outcome a = run(two_disks()), b = run(two_disks());
    auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
    for (const char* k : {"wall_time_s", "started", "finished"}) ja["provenance"].erase(k);  // when, not what
    for (const char* k : {"wall_time_s", "started", "finished"}) jb["provenance"].erase(k);  // when, not what
    EXPECT_EQ(ja.dump(), jb.dump());
    // and with two threads: bit-identical too (world.h design note)
    Outcome c = run(two_disks(), "--threads 2");
    auto jc = nlohmann::json::parse(c.out);
    for (const char* k : {"wall_time_s", "started", "finished"}) jc["provenance"].erase(k);  // when, not what
    jc["provenance"].erase("threads");
    ja["provenance"].erase("threads");
    EXPECT_EQ(ja.dump(), jc.dump());
}

struct BadInput {
    const char* name;
    std::string job;
    const char* field;  // must appear in the one error line
};

void PrintTo(const BadInput& b, std::ostream* os) { *os << b.name; }

class DemcalRunBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(DemcalRunBadInput, ExitsTwoWithOneLineNamingTheField) {
    const Outcome o = run(GetParam().job);
    EXPECT_EQ(o.exit_code, 2) << o.err;
    EXPECT_EQ(lines(o.err), 1) << o.err;
    EXPECT_NE(o.err.find(GetParam().field), std::string::npos) << o.err;
    EXPECT_TRUE(o.out.empty());
}

INSTANTIATE_TEST_SUITE_P(
    Cases, DemcalRunBadInput,
    ::testing::Values(BadInput{"malformed", R"({"scene": "custom", "params": {)", "malformed JSON"},
                      BadInput{"unknown_key", two_disks(", \"colour\": 3"), "/disks/0/colour"},
                      BadInput{"negative_radius",
                               R"({"scene": "custom", "params": {"disks": [{"radius": -1}], "steps": 1}})",
                               "/disks/0/radius"},
                      BadInput{"negative_beta", two_disks("", ", \"dp_nratio\": -0.1"), "/contact/dp_nratio"},
                      BadInput{"nan", two_disks(", \"vy\": NaN"), "malformed JSON"},
                      BadInput{"zero_mass", two_disks(", \"density\": 0"), "/disks/0/density"},
                      BadInput{"unknown_scene", R"({"scene": "ucss", "params": {}})", "/scene"},
                      BadInput{"negative_target",
                               R"({"scene": "calibrate_static", "params": {"targets": {"ucs_pa": -1e6}}})",
                               "/targets/ucs_pa"},
                      BadInput{"infinite_target",
                               R"({"scene": "calibrate_static", "params": {"targets": {"youngs_pa": 1e999}}})",
                               "number overflow"},  // JSON has no infinity: the parser refuses it
                      BadInput{"negative_confinement",
                               R"({"scene": "biaxial", "params": {"confining_pa": [1e6, -5e6]}})", "/confining_pa/1"}),
    [](const ::testing::TestParamInfo<BadInput>& p) { return std::string(p.param.name); });
