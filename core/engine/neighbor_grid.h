#pragma once
// Broad phase: a uniform cell grid rebuilt from scratch (counting sort of bodies into cells), O(N).
// Cells are at least 2 R_max + margin wide, so every candidate pair lies in the same or an
// adjacent cell. Periodic along x when asked (minimum image). Buffers are kept between calls.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "core/engine/bodies.h"

namespace demcal {

class NeighborGrid {
public:
    // Replaces `pairs` by every pair i < j whose surface gap is below `margin` [m], encoded as
    // (i << 32) | j, sorted ascending and unique: the same list on any number of threads.
    void find_pairs(const Bodies& bodies, double margin,
                    const std::optional<std::pair<double, double>>& periodic_x,
                    std::vector<std::uint64_t>& pairs, int threads = 1);
    // Bytes held by the kept buffers (capacity).
    std::size_t memory_bytes() const {
        return (cell_of_.capacity() + cell_start_.capacity() + sorted_.capacity() + cursor_.capacity()) *
               sizeof(std::uint32_t);
    }
    // Below this many bodies the search runs on one thread: a team's wake-up costs more than
    // the split saves.
    static constexpr std::size_t parallel_search_min = 16384;

private:
    std::vector<std::uint32_t> cell_of_;     // body -> cell
    std::vector<std::uint32_t> cell_start_;  // cell -> first index into sorted_ (size cells+1)
    std::vector<std::uint32_t> sorted_;      // bodies ordered by cell
    std::vector<std::uint32_t> cursor_;      // counting-sort scratch
    std::vector<std::vector<std::uint64_t>> parts_;  // threads 1.. of a search (empty between searches)
};

inline std::uint64_t pair_key(std::uint32_t i, std::uint32_t j) {
    return (static_cast<std::uint64_t>(i) << 32) | j;
}
inline std::uint32_t key_first(std::uint64_t k) { return static_cast<std::uint32_t>(k >> 32); }
inline std::uint32_t key_second(std::uint64_t k) { return static_cast<std::uint32_t>(k & 0xffffffffu); }

}  // namespace demcal
