#pragma once
// The overlap test of genesis's random sequential addition (core/scenes/specimen.cpp, stage 1):
// the disks placed so far on a grid of cells at least one placement diameter wide, so a new disk
// can only meet those of its own cell and the eight around it (x wraps round in a periodic box).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace demcal {

class PlacementGrid {
public:
    // A w x h box [m], cells >= `cell` [m], room for n disks.
    PlacementGrid(double w, double h, double cell, bool periodic_x, std::size_t n);
    // True when a disk of radius r at (x, y) overlaps none placed so far.
    bool fits(double x, double y, double r) const;
    void add(double x, double y, double r);

private:
    double w_;
    bool periodic_;
    std::size_t nx_, ny_;
    double cw_, ch_;  // [m] cell size
    std::vector<std::vector<std::uint32_t>> cells_;
    std::vector<double> px_, py_, pr_;  // [m] the placed disks
};

}  // namespace demcal
