#include "core/engine/neighbor_grid.h"

#include <algorithm>
#include <cmath>

#include "core/engine/min_image.h"

namespace demcal {

namespace {

// The cell layout of one search: nx * ny cells, cw wide along x (the period / nx when periodic)
// and h high, starting at (xmin, ymin).
struct GridShape {
    double xmin = 0.0, ymin = 0.0, cw = 0.0, h = 0.0, period = 0.0;
    std::size_t nx = 1, ny = 1;
    bool periodic = false;
    std::size_t cells() const { return nx * ny; }
};

// Stage 1: the box the bodies span and cells at least 2 R_max + margin wide.
GridShape shape_of(const Bodies& b, double margin, const std::optional<std::pair<double, double>>& periodic_x) {
    const std::size_t n = b.size();
    double xmin = b.x[0], xmax = b.x[0], ymin = b.y[0], ymax = b.y[0], rmax = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        xmin = std::min(xmin, b.x[i]); xmax = std::max(xmax, b.x[i]);
        ymin = std::min(ymin, b.y[i]); ymax = std::max(ymax, b.y[i]);
        rmax = std::max(rmax, b.radius[i]);
    }
    GridShape g;
    g.periodic = periodic_x.has_value();
    if (g.periodic) {
        xmin = periodic_x->first;
        g.period = periodic_x->second - periodic_x->first;
        xmax = periodic_x->second;
    }
    double h = 2.0 * rmax + margin;
    const double width = std::max(xmax - xmin, h);
    const double height = std::max(ymax - ymin, h);
    // Cap the number of cells near 4 N so that a sparse or very tall domain stays O(N) in memory.
    const double max_cells = 4.0 * static_cast<double>(n) + 16.0;
    while ((width / h) * (height / h) > max_cells) h *= 1.5;
    g.nx = std::max<std::size_t>(1, static_cast<std::size_t>(width / h));
    g.ny = std::max<std::size_t>(1, static_cast<std::size_t>(height / h) + 1);
    g.cw = g.periodic ? g.period / static_cast<double>(g.nx) : h;
    g.h = h;
    g.xmin = xmin;
    g.ymin = ymin;
    return g;
}

// Stage 2: a counting sort of the bodies into cells: cell c holds sorted[start[c] .. start[c+1]).
void bin_bodies(const Bodies& b, const GridShape& g, std::vector<std::uint32_t>& cell_of,
                std::vector<std::uint32_t>& start, std::vector<std::uint32_t>& sorted,
                std::vector<std::uint32_t>& cursor) {
    const std::size_t n = b.size();
    cell_of.resize(n);
    start.assign(g.cells() + 1, 0);
    sorted.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        auto ix = static_cast<long>(std::floor((b.x[i] - g.xmin) / g.cw));
        auto iy = static_cast<long>(std::floor((b.y[i] - g.ymin) / g.h));
        ix = std::clamp(ix, 0L, static_cast<long>(g.nx) - 1);
        iy = std::clamp(iy, 0L, static_cast<long>(g.ny) - 1);
        cell_of[i] = static_cast<std::uint32_t>(static_cast<std::size_t>(iy) * g.nx + static_cast<std::size_t>(ix));
        ++start[cell_of[i] + 1];
    }
    for (std::size_t c = 0; c < g.cells(); ++c) start[c + 1] += start[c];
    cursor.assign(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) sorted[cursor[cell_of[i]]++] = static_cast<std::uint32_t>(i);
}

// Stage 3, for bodies [i0, i1) in index order: the bodies j > i of the 3x3 cells around i's cell
// whose surface gap is below margin, appended as (i, j). Each body's few pairs are sorted (and,
// when a periodic row has fewer than 3 cells and so meets a cell twice, made unique) in place,
// so the whole range comes out ascending: no sort of the full list (which was a fifth of the
// search), and ranges of bodies can be searched on separate threads and joined in order.
void sweep_bodies(const Bodies& b, const GridShape& g, double margin, const std::vector<std::uint32_t>& cell_of,
                  const std::vector<std::uint32_t>& start, const std::vector<std::uint32_t>& sorted,
                  std::size_t i0, std::size_t i1, std::vector<std::uint64_t>& pairs) {
    const std::size_t nx = g.nx, ny = g.ny;
    const auto nx32 = static_cast<std::uint32_t>(nx);
    const bool repeats = g.periodic && nx < 3;
    // the bodies j > i among sorted[e0, e1) within margin of i
    auto scan = [&](std::uint32_t i, std::uint32_t e0, std::uint32_t e1) {
        const double xi = b.x[i], yi = b.y[i], ri = b.radius[i];
        for (std::uint32_t e = e0; e < e1; ++e) {
            const std::uint32_t j = sorted[e];
            if (j <= i) continue;
            double dx = b.x[j] - xi;
            if (g.periodic) dx = min_image(dx, g.period);
            const double dy = b.y[j] - yi;
            const double reach = ri + b.radius[j] + margin;
            if (dx * dx + dy * dy < reach * reach) pairs.push_back(pair_key(i, j));
        }
    };
    for (std::size_t ii = i0; ii < i1; ++ii) {
        const auto i = static_cast<std::uint32_t>(ii);
        const std::uint32_t cy = cell_of[i] / nx32, cx = cell_of[i] - cy * nx32;
        const std::size_t first = pairs.size();
        for (std::size_t ncy = cy > 0 ? cy - 1 : 0; ncy <= std::min<std::size_t>(ny - 1, cy + 1); ++ncy) {
            const std::size_t row = ncy * nx;
            if (!g.periodic) {
                // the row's (up to) three cells are adjacent in `sorted`: one range
                const std::size_t lo = cx > 0 ? cx - 1 : 0, hi = std::min<std::size_t>(nx - 1, cx + 1);
                scan(i, start[row + lo], start[row + hi + 1]);
            } else {
                for (std::size_t k = 0; k < 3; ++k) {
                    const std::size_t ncx = (cx + nx + k - 1) % nx;
                    scan(i, start[row + ncx], start[row + ncx + 1]);
                }
            }
        }
        // a body's few pairs: an insertion sort (std::sort's set-up cost more than the sort)
        for (std::size_t a = first + 1; a < pairs.size(); ++a) {
            const std::uint64_t v = pairs[a];
            std::size_t k = a;
            for (; k > first && pairs[k - 1] > v; --k) pairs[k] = pairs[k - 1];
            pairs[k] = v;
        }
        const auto begin = pairs.begin() + static_cast<std::ptrdiff_t>(first);
        if (repeats) pairs.erase(std::unique(begin, pairs.end()), pairs.end());
    }
}

}  // namespace

void NeighborGrid::find_pairs(const Bodies& b, double margin,
                              const std::optional<std::pair<double, double>>& periodic_x,
                              std::vector<std::uint64_t>& pairs, int threads) {
    pairs.clear();
    if (b.size() < 2) return;
    const GridShape g = shape_of(b, margin, periodic_x);
    bin_bodies(b, g, cell_of_, cell_start_, sorted_, cursor_);
    const std::size_t n = b.size();
    const auto team = static_cast<std::size_t>(n >= parallel_search_min && threads > 1 ? threads : 1);
    if (team == 1) {
        sweep_bodies(b, g, margin, cell_of_, cell_start_, sorted_, 0, n, pairs);
        return;
    }
    // Thread t searches bodies [n t / team, n (t+1) / team): thread 0 into `pairs`, the others
    // into lists of their own, joined after it in thread order, which is body order: the same
    // list on any team. The others' lists are released after the join (a kept copy would add
    // 8 B per pair to the state between searches).
    if (parts_.size() < team - 1) parts_.resize(team - 1);
#pragma omp parallel for num_threads(threads) schedule(static, 1)
    for (std::size_t t = 0; t < team; ++t)
        sweep_bodies(b, g, margin, cell_of_, cell_start_, sorted_, n * t / team, n * (t + 1) / team,
                     t == 0 ? pairs : parts_[t - 1]);
    for (auto& part : parts_) {
        pairs.insert(pairs.end(), part.begin(), part.end());
        std::vector<std::uint64_t>().swap(part);
    }
}

}  // namespace demcal
