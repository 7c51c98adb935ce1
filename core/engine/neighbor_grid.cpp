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

// Stage 3: a full 3x3 stencil around every cell, emitting each close pair once as (min, max);
// duplicates (possible when the periodic direction has fewer than 3 cells) are left to stage 4.
void sweep_stencil(const Bodies& b, const GridShape& g, double margin, const std::vector<std::uint32_t>& start,
                   const std::vector<std::uint32_t>& sorted, std::vector<std::uint64_t>& pairs) {
    auto check = [&](std::uint32_t i, std::uint32_t j) {
        double dx = b.x[j] - b.x[i];
        if (g.periodic) dx = min_image(dx, g.period);
        const double dy = b.y[j] - b.y[i];
        const double reach = b.radius[i] + b.radius[j] + margin;
        if (dx * dx + dy * dy < reach * reach) pairs.push_back(pair_key(i, j));
    };
    // the neighbour cell (cx + ox, cy + oy), or -1 outside a non-periodic grid
    auto neighbour = [&](std::size_t cx, std::size_t cy, long ox, long oy) -> long {
        const long ncy = static_cast<long>(cy) + oy;
        if (ncy < 0 || ncy >= static_cast<long>(g.ny)) return -1;
        long ncx = static_cast<long>(cx) + ox;
        if (g.periodic) ncx = (ncx + static_cast<long>(g.nx)) % static_cast<long>(g.nx);
        else if (ncx < 0 || ncx >= static_cast<long>(g.nx)) return -1;
        return ncy * static_cast<long>(g.nx) + ncx;
    };
    for (std::size_t cy = 0; cy < g.ny; ++cy) {
        for (std::size_t cx = 0; cx < g.nx; ++cx) {
            const std::size_t c = cy * g.nx + cx;
            for (std::uint32_t a = start[c]; a < start[c + 1]; ++a) {
                const std::uint32_t i = sorted[a];
                for (long oy = -1; oy <= 1; ++oy) {
                    for (long ox = -1; ox <= 1; ++ox) {
                        const long nc = neighbour(cx, cy, ox, oy);
                        if (nc < 0) continue;
                        const auto ncu = static_cast<std::size_t>(nc);
                        for (std::uint32_t e = start[ncu]; e < start[ncu + 1]; ++e) {
                            const std::uint32_t j = sorted[e];
                            if (j > i) check(i, j);
                        }
                    }
                }
            }
        }
    }
}

}  // namespace

void NeighborGrid::find_pairs(const Bodies& b, double margin,
                              const std::optional<std::pair<double, double>>& periodic_x,
                              std::vector<std::uint64_t>& pairs) {
    pairs.clear();
    if (b.size() < 2) return;
    const GridShape g = shape_of(b, margin, periodic_x);
    bin_bodies(b, g, cell_of_, cell_start_, sorted_, cursor_);
    sweep_stencil(b, g, margin, cell_start_, sorted_, pairs);
    // Stage 4: the order World's merge needs (ascending keys), each pair once.
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
}

}  // namespace demcal
