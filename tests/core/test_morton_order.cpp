// The Morton numbering genesis gives the bodies of a large specimen (core/scenes/morton_order.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <numeric>
#include <random>
#include <vector>

#include "core/scenes/morton_order.h"

using namespace demcal;

TEST(MortonOrder, VisitsTheCellsOfASquareInZOrder) {
    // cell centres of a 4 x 4 grid, given row by row
    std::vector<double> x, y;
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
            x.push_back(i + 0.5);
            y.push_back(j + 0.5);
        }
    const std::vector<std::uint32_t> order = morton_order(x, y, 1.0);
    // Z order: each 2 x 2 quadrant before the next, each quadrant (0,0) (1,0) (0,1) (1,1)
    const std::vector<std::uint32_t> expected{0, 1, 4, 5, 2, 3, 6, 7, 8, 9, 12, 13, 10, 11, 14, 15};
    EXPECT_EQ(order, expected);
}

TEST(MortonOrder, KeepsTheInputOrderWithinACell) {
    const std::vector<double> x{0.9, 0.1, 1.5, 0.5}, y{0.2, 0.8, 0.5, 0.5};
    const std::vector<std::uint32_t> order = morton_order(x, y, 1.0);
    EXPECT_EQ(order, (std::vector<std::uint32_t>{0, 1, 3, 2}));
}

TEST(MortonOrder, IsAPermutationThatPutsNeighboursNearInMemory) {
    // 40 000 points scattered over a 200 x 200 box: neighbours (closer than one cell) are, in
    // the curve's numbering, a median few hundred apart; numbered at random, n/3 apart.
    const std::size_t n = 40000;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 200.0);
    std::vector<double> x(n), y(n);
    for (std::size_t k = 0; k < n; ++k) {
        x[k] = u(rng);
        y[k] = u(rng);
    }
    const std::vector<std::uint32_t> order = morton_order(x, y, 1.0);
    std::vector<std::uint32_t> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    std::vector<std::uint32_t> identity(n);
    std::iota(identity.begin(), identity.end(), 0u);
    ASSERT_EQ(sorted, identity);

    std::vector<std::uint32_t> rank(n);
    for (std::size_t k = 0; k < n; ++k) rank[order[k]] = static_cast<std::uint32_t>(k);
    std::vector<long> gaps;
    for (std::size_t a = 0; a < 2000; ++a)  // each of the first 2 000 points against all others
        for (std::size_t b = 0; b < n; ++b)
            if (a != b && (x[a] - x[b]) * (x[a] - x[b]) + (y[a] - y[b]) * (y[a] - y[b]) < 1.0)
                gaps.push_back(std::labs(static_cast<long>(rank[a]) - static_cast<long>(rank[b])));
    ASSERT_GT(gaps.size(), 1000u);
    std::nth_element(gaps.begin(), gaps.begin() + static_cast<long>(gaps.size() / 2), gaps.end());
    EXPECT_LT(gaps[gaps.size() / 2], 1000);  // against ~13 000 for the input (random) numbering
}
