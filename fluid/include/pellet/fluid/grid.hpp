#pragma once
/// @file grid.hpp
/// The fluid grid: cubic cells of size h covering the fluid region (a vertical cylinder, the
/// pipe's inside, or a box). Only cells with open volume are active; a cell cut by the pipe
/// wall carries its open volume fraction. OpenVDB holds the sparse topology (an Int32 tree
/// from cell coordinates to a dense index); the solvers work on the dense per-cell arrays.

#include "pellet/engine/vec3.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace pellet::fluid {

/// The fluid region. The flow axis is z (inlet at zMin, outlet at zMax).
struct Region {
    enum class Shape { Cylinder, Box } shape = Shape::Cylinder;
    double centerX = 0.0, centerY = 0.0, radius = 0.0; ///< cylinder [m]
    Vec3 boxMin, boxMax;                               ///< box [m] (x, y; z from zMin, zMax)
    double zMin = 0.0, zMax = 0.0;                     ///< [m]
    std::array<bool, 3> periodic{};                    ///< box: the faces of these axes wrap
    double crossSection() const;                       ///< [m^2]
    /// Whether p lies inside (periodic axes of a box do not bound it).
    bool contains(const Vec3& p) const;
};

class Grid {
public:
    /// The cell size is the largest not above `cellSize` that divides the region's height.
    Grid(const Region& region, double cellSize);
    ~Grid();
    Grid(Grid&&) noexcept;

    std::size_t size() const { return mIjk.size(); }
    double cellSize() const { return mH; }
    double cellVolume() const { return mH * mH * mH; }
    const Region& region() const { return mRegion; }

    /// Dense index of the active cell with integer coordinates ijk, or -1. Every layer has the
    /// same cross-section, so this reads a small 2D table instead of walking the OpenVDB tree
    /// (the tree's accessor cost 16 us per step for 100 particles in the coupling's hot loop).
    std::int32_t find(int i, int j, int k) const
    {
        if (mWraps) wrap(i, j, k);
        const int a = i + mNx, b = j + mNy;
        if (a < 0 || b < 0 || a >= 2 * mNx || b >= 2 * mNy || k < 0 || k >= mLayers) return -1;
        const std::int32_t s = mSection[std::size_t(a * 2 * mNy + b)];
        return s < 0 ? -1 : std::int32_t(k) * mPerLayer + s;
    }
    /// The OpenVDB tree's answer for the same question (tests compare the two).
    std::int32_t findInTree(int i, int j, int k) const;
    std::size_t cellsPerLayer() const { return std::size_t(mPerLayer); }
    /// Integer coordinates of the cell holding point p (it may be inactive).
    std::array<int, 3> cellOf(const Vec3& p) const;
    /// The active cell holding point p, -1 if it is inactive or outside the grid.
    std::int32_t cellAt(const Vec3& p) const
    {
        const auto q = cellOf(p);
        return find(q[0], q[1], q[2]);
    }
    Vec3 cellLow(const std::array<int, 3>& ijk) const;
    Vec3 center(std::size_t c) const;

    const std::array<int, 3>& ijk(std::size_t c) const { return mIjk[c]; }
    /// Open volume fraction of each active cell, in (0, 1].
    const std::vector<double>& openFraction() const { return mOpen; }
    /// Open volume of cell c [m^3].
    double openVolume(std::size_t c) const { return mOpen[c] * cellVolume(); }
    /// Neighbours -x, +x, -y, +y, -z, +z (-1 across a wall, the inlet or the outlet).
    const std::array<std::int32_t, 6>& neighbors(std::size_t c) const { return mNeighbors[c]; }
    /// The same with the cell itself where there is none: stencils give that entry a zero
    /// coefficient, so their loops need no branch.
    const std::array<std::uint32_t, 6>& neighborsOrSelf(std::size_t c) const { return mNeighborsOrSelf[c]; }
    /// Open area fraction of the face between c and its neighbour in direction f (0..5).
    double faceFraction(std::size_t c, int f) const { return mFace[c][std::size_t(f)]; }

    /// Area of the lateral wall (the pipe or the box's sides) inside cell c [m^2], and the
    /// distance from the cell's centre to it [m], clamped to [h/10, h] (0 area: no wall).
    double wallArea(std::size_t c) const { return mWallArea[c]; }
    double wallDistance(std::size_t c) const { return mWallDistance[c]; }

    /// Whether the layers wrap (a periodic box along z: no inlet, no outlet).
    bool periodicLayers() const { return mRegion.periodic[2]; }

    /// Axial slabs: layer of cell c counted from the inlet, and the number of layers.
    int layer(std::size_t c) const { return mIjk[c][2]; }
    int layers() const { return mLayers; }

private:
    void connectCells();
    void computeWalls(int nx, int ny);
    /// Integer coordinates moved into the box along its periodic axes.
    void wrap(int& i, int& j, int& k) const
    {
        auto into = [](int& q, int lo, int n) { q = lo + ((q - lo) % n + n) % n; };
        if (mRegion.periodic[0]) into(i, -mNx, 2 * mNx);
        if (mRegion.periodic[1]) into(j, -mNy, 2 * mNy);
        if (mRegion.periodic[2]) into(k, 0, mLayers);
    }

    Region mRegion;
    double mH;
    Vec3 mOrigin; ///< low corner of cell (0, 0, 0)
    int mLayers = 0, mNx = 0, mNy = 0;
    bool mWraps = false;
    std::int32_t mPerLayer = 0;
    std::vector<std::int32_t> mSection; ///< (2 nx) x (2 ny) cross-section -> index within a layer
    std::vector<std::array<int, 3>> mIjk;
    std::vector<double> mOpen;
    std::vector<std::array<std::int32_t, 6>> mNeighbors;
    std::vector<std::array<std::uint32_t, 6>> mNeighborsOrSelf;
    std::vector<std::array<double, 6>> mFace;
    std::vector<double> mWallArea, mWallDistance;
    struct Index; // the OpenVDB tree
    std::unique_ptr<Index> mIndex;
};

} // namespace pellet::fluid
