#include "core/scenes/morton_order.h"

#include <algorithm>
#include <numeric>

namespace demcal {

namespace {

// The low 32 bits of v moved to the even bits of the result.
std::uint64_t spread_bits(std::uint64_t v) {
    v &= 0xffffffffull;
    v = (v | (v << 16)) & 0x0000ffff0000ffffull;
    v = (v | (v << 8)) & 0x00ff00ff00ff00ffull;
    v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0full;
    v = (v | (v << 2)) & 0x3333333333333333ull;
    v = (v | (v << 1)) & 0x5555555555555555ull;
    return v;
}

}  // namespace

std::vector<std::uint32_t> morton_order(const std::vector<double>& x, const std::vector<double>& y, double cell) {
    const std::size_t n = x.size();
    std::vector<std::uint64_t> code(n);
    for (std::size_t i = 0; i < n; ++i) {
        const auto cx = static_cast<std::uint64_t>(std::max(0.0, x[i] / cell));
        const auto cy = static_cast<std::uint64_t>(std::max(0.0, y[i] / cell));
        code[i] = spread_bits(cx) | (spread_bits(cy) << 1);
    }
    std::vector<std::uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return code[a] < code[b]; });
    return order;
}

}  // namespace demcal
