#include "core/scenes/placement_grid.h"

#include <algorithm>
#include <cmath>

namespace demcal {

PlacementGrid::PlacementGrid(double w, double h, double cell, bool periodic_x, std::size_t n)
    : w_(w),
      periodic_(periodic_x),
      nx_(static_cast<std::size_t>(std::max(1.0, std::floor(w / cell)))),
      ny_(static_cast<std::size_t>(std::max(1.0, std::floor(h / cell)))),
      cw_(w / static_cast<double>(nx_)),
      ch_(h / static_cast<double>(ny_)),
      cells_(nx_ * ny_) {
    px_.reserve(n);
    py_.reserve(n);
    pr_.reserve(n);
}

bool PlacementGrid::fits(double x, double y, double r) const {
    const auto cx = static_cast<long>(std::min(x / cw_, static_cast<double>(nx_) - 1.0));
    const auto cy = static_cast<long>(std::min(y / ch_, static_cast<double>(ny_) - 1.0));
    for (long dy = -1; dy <= 1; ++dy) {
        const long yy = cy + dy;
        if (yy < 0 || yy >= static_cast<long>(ny_)) continue;
        for (long dx = -1; dx <= 1; ++dx) {
            long xx = cx + dx;
            if (periodic_) xx = (xx + static_cast<long>(nx_)) % static_cast<long>(nx_);
            else if (xx < 0 || xx >= static_cast<long>(nx_)) continue;
            for (auto k : cells_[static_cast<std::size_t>(yy) * nx_ + static_cast<std::size_t>(xx)]) {
                double ddx = px_[k] - x;
                if (periodic_) ddx -= w_ * std::round(ddx / w_);
                const double ddy = py_[k] - y;
                const double rr = pr_[k] + r;
                if (ddx * ddx + ddy * ddy < rr * rr) return false;
            }
        }
        if (nx_ < 3 && periodic_) break;  // tiny periodic boxes: cells repeat, checked once
    }
    return true;
}

void PlacementGrid::add(double x, double y, double r) {
    const auto cx = static_cast<std::size_t>(std::min(x / cw_, static_cast<double>(nx_) - 1.0));
    const auto cy = static_cast<std::size_t>(std::min(y / ch_, static_cast<double>(ny_) - 1.0));
    cells_[cy * nx_ + cx].push_back(static_cast<std::uint32_t>(px_.size()));
    px_.push_back(x);
    py_.push_back(y);
    pr_.push_back(r);
}

}  // namespace demcal
