// Genesis (core/specimen.h): validation, determinism, the caches, the exact rebuild, the JSON side
// and demcal-run's exit code. The paper-size checks are in the slow suite (test_ucs.cpp).
#include <gtest/gtest.h>

#include <numbers>
#include <nlohmann/json.hpp>

#include <array>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/scenes/genesis_scene.h"
#include "core/scenes/specimen.h"
#include "io/genesis_json.h"
#include "io/job.h"

using namespace demcal;

namespace {

SpecimenDef tiny(std::uint64_t seed = 1) {
    SpecimenDef d;
    d.width = 0.012;
    d.height = 0.012;
    d.seed = seed;
    return d;
}

std::string field_of(const SpecimenDef& d) {
    try {
        validate(d);
    } catch (const InputError& e) {
        return e.field();
    }
    return "";
}

std::string temp_dir(const std::string& name) {
    const auto p = std::filesystem::path(::testing::TempDir()) / (name + std::to_string(::getpid()));
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p);
    return p.string();
}

// Every per-body array's bytes, in Bodies::for_each_array order.
std::string body_bytes(const Bodies& b) {
    std::string s;
    b.for_each_array([&](const auto& v) {
        s.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(v[0]));
    });
    return s;
}

std::uint64_t fnv1a(const std::string& bytes, std::uint64_t h = 1469598103934665603ull) {
    for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
    return h;
}

// Every body array and every contact key and bond state of a specimen.
std::uint64_t specimen_hash(const Specimen& s) {
    std::string bytes = body_bytes(s.bodies);
    bytes.append(reinterpret_cast<const char*>(s.contacts.key.data()), s.contacts.key.size() * sizeof(std::uint64_t));
    for (const auto& st : s.contacts.state)
        bytes.append(reinterpret_cast<const char*>(&st.pb_fn), sizeof st.pb_fn);
    return fnv1a(bytes);
}

// Set from the printed values when genesis or the engine changes on purpose (STYLE §11); the
// refactor of Genesis::place into stages (draw_radii, scatter_disks, add_vessel) kept them.
// Changed with genesis_version 4 (switching defects given up after 16 steps) and 6 (the rotation
// angle, hashed with the body arrays, is gone; the specimens are the same, as the fast scenes'
// result files show).
constexpr std::uint64_t kTinyHash = 8646800210227857051ull;
constexpr std::uint64_t kTinyPeriodicHash = 8127245786093349814ull;

}  // namespace

TEST(Genesis, TinySpecimensReproduceTheirRecordedHashes) {
    SpecimenDef periodic = tiny(2);
    periodic.width = 0.03;
    periodic.periodic_x = true;
    const std::uint64_t a = specimen_hash(generate_specimen(tiny(7), RunContext{}));
    const std::uint64_t b = specimen_hash(generate_specimen(periodic, RunContext{}));
    std::printf("[ report ] tiny specimen hash %lluull, periodic %lluull\n", static_cast<unsigned long long>(a),
                static_cast<unsigned long long>(b));
    EXPECT_EQ(a, kTinyHash);
    EXPECT_EQ(b, kTinyPeriodicHash);
}

TEST(Genesis, BadParametersNameTheField) {
    SpecimenDef d;
    d.d_min = 3e-3;
    EXPECT_EQ(field_of(d), "/d_min");
    d = SpecimenDef{};
    d.porosity = 1.0;
    EXPECT_EQ(field_of(d), "/porosity");
    d = SpecimenDef{};
    d.model.bond.pb_ten = -1.0;
    EXPECT_EQ(field_of(d), "/pb_ten");
    d = SpecimenDef{};
    d.width = 0.001;
    EXPECT_EQ(field_of(d), "/width");
    EXPECT_THROW(generate_specimen(d, RunContext{}), InputError);
}

TEST(Genesis, TinySpecimenIsBondedAndDeterministic) {
    clear_specimen_cache();
    const Specimen a = generate_specimen(tiny(7), RunContext{});
    clear_specimen_cache();
    const Specimen b = generate_specimen(tiny(7), RunContext{});
    const Specimen c = generate_specimen(tiny(8), RunContext{});
    // The disks fill the vessel to the target porosity plus the wall effect, measured from the
    // radii and the box (not from the count genesis placed). Against a flat wall the first half
    // diameter is about half empty, so the walls add at most perimeter x d_mean / 4 of void to
    // the box area; the servo may also shrink or grow the radii by a few per cent (0.02 in phi).
    double solid = 0.0, dsum = 0.0;
    for (double r : a.bodies.radius) {
        solid += std::numbers::pi * r * r;
        dsum += 2.0 * r;
    }
    const double w = a.box_x_max - a.box_x_min, h = a.box_y_max - a.box_y_min;
    const double phi = 1.0 - solid / (w * h);
    const double wall_excess = 2.0 * (w + h) * (dsum / static_cast<double>(a.bodies.size())) / 4.0 / (w * h);
    EXPECT_GE(phi, tiny().porosity - 0.02);
    EXPECT_LE(phi, tiny().porosity + wall_excess);
    EXPECT_NEAR(a.stats.porosity, phi, 1e-9);
    EXPECT_GT(a.stats.bonds, a.stats.particles);
    ASSERT_EQ(a.bodies.size(), b.bodies.size());
    EXPECT_EQ(a.bodies.x, b.bodies.x);
    EXPECT_EQ(a.bodies.y, b.bodies.y);
    EXPECT_EQ(a.bodies.radius, b.bodies.radius);
    EXPECT_EQ(a.contacts.key, b.contacts.key);
    EXPECT_NE(a.bodies.x, c.bodies.x);
}

TEST(Genesis, DensityIsBulkGivesGrainDensity) {
    SpecimenDef d = tiny(3);
    d.density_is_bulk = true;
    const Specimen s = generate_specimen(d, RunContext{});
    EXPECT_DOUBLE_EQ(s.stats.grain_density, 2500.0 / (1.0 - 0.16));
}

TEST(Genesis, FileCacheRoundTripsAndSurvivesCorruption) {
    RunContext ctx;
    ctx.cache_dir = temp_dir("demcal_specimen_cache");
    clear_specimen_cache();
    const Specimen a = generate_specimen(tiny(11), ctx);
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(ctx.cache_dir))
        if (e.path().extension() != ".lock") files.push_back(e.path());  // the build lock (CacheLock) stays
    ASSERT_EQ(files.size(), 1u);
    EXPECT_EQ(files[0].extension(), ".bin");

    clear_specimen_cache();
    SpecimenSource source = SpecimenSource::generated;
    const Specimen b = generate_specimen(tiny(11), ctx, &source);
    EXPECT_EQ(source, SpecimenSource::file_cache);
    EXPECT_EQ(body_bytes(a.bodies), body_bytes(b.bodies));  // every per-body array round-trips
    generate_specimen(tiny(11), ctx, &source);
    EXPECT_EQ(source, SpecimenSource::memory_cache);
    EXPECT_EQ(a.bodies.x, b.bodies.x);
    EXPECT_EQ(a.contacts.key, b.contacts.key);
    EXPECT_EQ(a.stats.bonds, b.stats.bonds);

    // corrupt one byte in the middle: ignored and regenerated (identical), file rewritten
    {
        std::fstream f(files[0], std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(static_cast<std::streamoff>(std::filesystem::file_size(files[0]) / 2));
        f.put('\x5a');
    }
    clear_specimen_cache();
    const Specimen c = generate_specimen(tiny(11), ctx, &source);
    EXPECT_EQ(source, SpecimenSource::generated);
    EXPECT_EQ(a.bodies.x, c.bodies.x);
    clear_specimen_cache();
    const Specimen d = generate_specimen(tiny(11), ctx, &source);
    EXPECT_EQ(source, SpecimenSource::file_cache);  // the rewritten file is read again
    std::filesystem::remove_all(ctx.cache_dir);
}

// Two runs sharing a cache dir (here threads; Slurm jobs on nodes in production) ask for the same
// specimen at once: one builds it, the other waits on the cache lock and reads the file.
TEST(Genesis, ConcurrentRunsBuildASpecimenOnce) {
    const std::string dir = temp_dir("demcal_specimen_lock");
    clear_specimen_cache();
    std::atomic<int> reused{0};
    std::vector<Specimen> out(2);
    std::vector<std::thread> runs;
    for (int k = 0; k < 2; ++k)
        runs.emplace_back([&, k] {
            RunContext ctx;
            ctx.cache_dir = dir;
            ctx.log = [&](LogLevel, std::string_view m) {
                if (m.starts_with("genesis: specimen from")) ++reused;
            };
            out[static_cast<std::size_t>(k)] = generate_specimen(tiny(13), ctx);
        });
    for (auto& t : runs) t.join();
    EXPECT_EQ(reused.load(), 1) << "both runs built the specimen (or neither did)";
    EXPECT_EQ(out[0].bodies.x, out[1].bodies.x);
    std::filesystem::remove_all(dir);
}

TEST(Genesis, WorldFromSpecimenRestoresContactsAndBonds) {
    const Specimen s = generate_specimen(tiny(5), RunContext{});
    WorldSettings ws;
    ws.model = s.def.model;
    World w = world_from_specimen(s, ws);
    EXPECT_EQ(w.bodies().x, s.bodies.x);
    EXPECT_EQ(w.bond_counts().intact, s.stats.bonds);
    EXPECT_TRUE(w.walls().empty());
    // a bonded specimen at rest stays put
    w.run(200, RunContext{});
    double moved = 0.0;
    for (std::size_t i = 0; i < s.bodies.size(); ++i)
        moved = std::max(moved, std::hypot(w.bodies().x[i] - s.bodies.x[i], w.bodies().y[i] - s.bodies.y[i]));
    EXPECT_LT(moved, 1e-3 * s.bodies.radius[0]);
    EXPECT_EQ(w.bond_counts().intact, s.stats.bonds);
}

TEST(Genesis, PeriodicStripHasNoSideWalls) {
    SpecimenDef d = tiny(2);
    d.width = 0.03;
    d.periodic_x = true;
    const Specimen s = generate_specimen(d, RunContext{});
    EXPECT_DOUBLE_EQ(s.box_x_min, 0.0);
    EXPECT_DOUBLE_EQ(s.box_x_max, 0.03);
    for (double x : s.bodies.x) {
        EXPECT_GE(x, 0.0);
        EXPECT_LT(x, 0.03);
    }
    EXPECT_GT(s.stats.bonds, s.stats.particles);
}

TEST(GenesisJson, UnknownKeysAndDefaults) {
    EXPECT_THROW(io::genesis_def_from_json({{"widht", 0.05}}), InputError);
    const auto r = io::resolve_genesis(nlohmann::json::object());
    EXPECT_EQ(r["width"], 0.05);
    EXPECT_EQ(r["d_max"], 2.49e-3);
    EXPECT_EQ(r["pb_ten"], 70e6);
    EXPECT_EQ(r["fric"], 0.4);
    const auto f = io::resolve_genesis({{"fidelity", "fast"}, {"pb_coh", 1e8}});
    EXPECT_EQ(f["width"], 0.02);
    EXPECT_EQ(f["pb_coh"], 1e8);
    try {
        io::genesis_def_from_json({{"d_min", 3e-3}});
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "/d_min");
    }
}

TEST(GenesisJson, RunJobGivesSpecimenBlock) {
    const auto job = io::job_from_json(
        {{"scene", "genesis"}, {"params", {{"width", 0.012}, {"height", 0.012}, {"seed", 5}}}});
    const auto r = io::run_job(job, RunContext{});
    EXPECT_EQ(r["scene"], "genesis");
    EXPECT_GT(r["specimen"]["particles"].get<int>(), 20);
    EXPECT_TRUE(r["specimen"].contains("porosity"));
    EXPECT_TRUE(r["provenance"].contains("params"));
}

TEST(GenesisJson, DemcalRunExitsTwoOnBadInput) {
    const std::string dir = temp_dir("demcal_genesis_run");
    const std::string in = dir + "/job.json", err = dir + "/err.txt";
    std::ofstream(in) << R"({"scene": "ucs", "params": {"fidelity": "fast", "porosity": 1.2}})";
    const std::string cmd = std::string(DEMCAL_BINARY_DIR) + "/runner/demcal-run " + in + " >/dev/null 2>" + err;
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2);
    std::ifstream e(err);
    const std::string text((std::istreambuf_iterator<char>(e)), {});
    EXPECT_NE(text.find("porosity"), std::string::npos) << text;
    std::filesystem::remove_all(dir);
}
