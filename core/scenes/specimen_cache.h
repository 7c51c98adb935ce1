#pragma once
// The specimen cache: a generated Specimen kept in memory (the few most recent, bounded in count
// and particles, mutex-guarded) and, when a cache directory is given, in binary files.
//
// Design note. The key is a canonical byte string of the def (every field in a fixed order) and
// the genesis algorithm version. Files are named by the key's FNV-1a hash, written to a temp file
// and renamed (atomic), and checked on reading by magic, version, struct sizes, the full key and a
// trailing checksum; anything wrong is a cache miss, never an error. The body arrays are written
// through Bodies::for_each_array, so a new array cannot be silently dropped.

#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include "core/run_context.h"
#include "core/scenes/specimen.h"

namespace demcal {

// Bump when genesis or the file layout changes: invalidates every cached specimen.
// 2: the secant radius servo and capped cycle budgets; body arrays in Bodies::for_each_array order.
// 3: above 16 384 disks the bodies are numbered along a Morton curve (smaller specimens: as in 2).
// 4: the engine gives up a switching defect not cancelled within 16 steps (World::
//    switch_corrections): every specimen's settling changes.
// 5: (one commit, reverted) the contact normal from a reciprocal: other packings.
// 6: the bodies' accumulated rotation (read by nothing) is gone from the file's body arrays; the
//    specimens are those of 4.
inline constexpr std::uint32_t genesis_version = 6;

std::string specimen_cache_key(const SpecimenDef& def);
std::string serialize_specimen(const Specimen& s, const std::string& key);
// nullopt when the bytes are not a valid specimen for this key.
std::optional<Specimen> deserialize_specimen(const std::string& data, const std::string& key,
                                             const SpecimenDef& def);
std::string specimen_cache_path(const std::string& dir, const std::string& key);
std::optional<Specimen> read_specimen_file(const std::string& path, const std::string& key,
                                           const SpecimenDef& def);
// Atomic (temp file + rename); failures are warnings on ctx.
void write_specimen_file(const std::string& path, const std::string& data, const RunContext& ctx);

class SpecimenMemoryCache {
  public:
    void clear();
    std::shared_ptr<const Specimen> find(const std::string& key);
    void insert(const std::string& key, std::shared_ptr<const Specimen> s);

  private:
    static constexpr std::size_t max_entries = 8;
    static constexpr std::size_t max_particles = 400'000;
    std::mutex mutex_;
    std::list<std::pair<std::string, std::shared_ptr<const Specimen>>> entries_;
};

SpecimenMemoryCache& specimen_memory_cache();

// An exclusive flock on <cache file>.lock while one run builds a specimen, so concurrent runs
// (threads, processes, or Slurm jobs on nodes sharing the cache dir) never build the same one
// twice at once: the others wait, then read the file. flock is per open file, so threads of one
// process exclude each other too; on NFS Linux maps it to a POSIX byte-range lock. No lock (a
// read-only or lock-less filesystem) just means the old behaviour: build, rename atomically.
class SpecimenCacheLock {
public:
    SpecimenCacheLock() = default;
    ~SpecimenCacheLock();
    SpecimenCacheLock(const SpecimenCacheLock&) = delete;
    SpecimenCacheLock& operator=(const SpecimenCacheLock&) = delete;
    void acquire(const std::string& path);

private:
    int fd_ = -1;
};


}  // namespace demcal
