// NeighborGrid::find_pairs (core/engine/neighbor_grid.h) against its definition: every pair
// i < j whose surface gap is below the margin, ascending, each once; and the same list on one
// thread and on two (the search splits the bodies above parallel_search_min).
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "core/engine/bodies.h"
#include "core/engine/min_image.h"
#include "core/engine/neighbor_grid.h"

using namespace demcal;

namespace {

using Periodic = std::optional<std::pair<double, double>>;

// n disks of radius 1-2 mm scattered over a box whose area gives about `fill` of solid.
Bodies scatter(std::size_t n, double width, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double r_mean = 1.5e-3;
    const double area = static_cast<double>(n) * 3.14159 * r_mean * r_mean / 0.8;
    const double height = area / width;
    Bodies b;
    b.reserve(n);
    for (std::size_t i = 0; i < n; ++i) b.add(width * u(rng), height * u(rng), 1e-3 + 1e-3 * u(rng), 2500.0);
    return b;
}

bool close(const Bodies& b, std::uint32_t i, std::uint32_t j, double margin, const Periodic& periodic) {
    double dx = b.x[j] - b.x[i];
    if (periodic) dx = min_image(dx, periodic->second - periodic->first);
    const double dy = b.y[j] - b.y[i];
    const double reach = b.radius[i] + b.radius[j] + margin;
    return dx * dx + dy * dy < reach * reach;
}

// Every pair, the definition itself (quadratic: small models).
std::vector<std::uint64_t> all_pairs(const Bodies& b, double margin, const Periodic& periodic) {
    std::vector<std::uint64_t> out;
    const auto n = static_cast<std::uint32_t>(b.size());
    for (std::uint32_t i = 0; i < n; ++i)
        for (std::uint32_t j = i + 1; j < n; ++j)
            if (close(b, i, j, margin, periodic)) out.push_back(pair_key(i, j));
    return out;
}

// The same for a large non-periodic model: pairs can only be closer than the widest reach along
// x, so a sweep over the bodies sorted by x finds them all.
std::vector<std::uint64_t> swept_pairs(const Bodies& b, double margin) {
    std::vector<std::uint32_t> order(b.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t p, std::uint32_t q) { return b.x[p] < b.x[q]; });
    const double reach_max = 2.0 * *std::max_element(b.radius.begin(), b.radius.end()) + margin;
    std::vector<std::uint64_t> out;
    for (std::size_t a = 0; a < order.size(); ++a) {
        for (std::size_t c = a + 1; c < order.size() && b.x[order[c]] - b.x[order[a]] <= reach_max; ++c) {
            const std::uint32_t i = std::min(order[a], order[c]), j = std::max(order[a], order[c]);
            if (close(b, i, j, margin, std::nullopt)) out.push_back(pair_key(i, j));
        }
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<std::uint64_t> search(const Bodies& b, double margin, const Periodic& periodic, int threads) {
    NeighborGrid grid;
    std::vector<std::uint64_t> pairs;
    grid.find_pairs(b, margin, periodic, pairs, threads);
    return pairs;
}

}  // namespace

TEST(NeighborGrid, SmallModelsGiveEveryClosePairOnceInOrder) {
    const double margin = 0.3e-3;
    const Bodies b = scatter(1500, 0.06, 11);
    const auto expected = all_pairs(b, margin, std::nullopt);
    ASSERT_GT(expected.size(), 1000u);  // a packing, not a gas: the test has pairs to find
    EXPECT_EQ(search(b, margin, std::nullopt, 1), expected);
    // Periodic along x, also with a strip so narrow that the grid has one or two columns (a
    // cell then meets itself or its neighbour twice across the period).
    for (const double width : {0.06, 0.009, 0.005}) {
        const Bodies s = scatter(width > 0.01 ? 1500 : 300, width, 12);
        const Periodic periodic = std::make_pair(0.0, width);
        const auto want = all_pairs(s, margin, periodic);
        ASSERT_FALSE(want.empty());
        EXPECT_EQ(search(s, margin, periodic, 1), want) << "period " << width;
    }
}

TEST(NeighborGrid, LargeModelsGiveTheSameListOnTwoThreads) {
    const double margin = 0.3e-3;
    const std::size_t n = NeighborGrid::parallel_search_min + 3001;  // split into two ranges
    const Bodies b = scatter(n, 0.4, 13);
    const auto one = search(b, margin, std::nullopt, 1);
    EXPECT_EQ(one, swept_pairs(b, margin));
    EXPECT_EQ(search(b, margin, std::nullopt, 2), one);
    const Periodic periodic = std::make_pair(0.0, 0.4);
    EXPECT_EQ(search(b, margin, periodic, 2), search(b, margin, periodic, 1));
}
