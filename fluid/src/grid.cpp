#include "pellet/fluid/grid.hpp"

#include "geometry.hpp"

#include <openvdb/openvdb.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace pellet::fluid {

struct Grid::Index {
    openvdb::Int32Grid::Ptr grid;
    mutable openvdb::Int32Grid::ConstAccessor access;
    explicit Index(openvdb::Int32Grid::Ptr g) : grid(std::move(g)), access(grid->getConstAccessor()) {}
};

double Region::crossSection() const
{
    if (shape == Shape::Cylinder) return std::numbers::pi * radius * radius;
    return (boxMax.x - boxMin.x) * (boxMax.y - boxMin.y);
}

namespace {

/// Open area fraction of the square [x0, x1] x [y0, y1] in the region's cross-section.
double openArea(const Region& r, double x0, double x1, double y0, double y1)
{
    const double area = (x1 - x0) * (y1 - y0);
    if (r.shape == Region::Shape::Cylinder)
        return discRectangleArea(r.radius, x0 - r.centerX, x1 - r.centerX, y0 - r.centerY, y1 - r.centerY) / area;
    const double wx = std::max(0.0, std::min(x1, r.boxMax.x) - std::max(x0, r.boxMin.x));
    const double wy = std::max(0.0, std::min(y1, r.boxMax.y) - std::max(y0, r.boxMin.y));
    return wx * wy / area;
}

constexpr double kMinOpen = 1e-9; // cells with less open volume are left out

} // namespace

Grid::Grid(const Region& region, double h) : mRegion(region), mH(h)
{
    static const bool initialized = [] {
        openvdb::initialize();
        return true;
    }();
    (void)initialized;
    if (!(h > 0.0) || !(region.zMax > region.zMin))
        throw std::invalid_argument("fluid grid: empty region or cell size");
    double xlo, xhi, ylo, yhi;
    if (region.shape == Region::Shape::Cylinder) {
        xlo = region.centerX - region.radius, xhi = region.centerX + region.radius;
        ylo = region.centerY - region.radius, yhi = region.centerY + region.radius;
    } else {
        xlo = region.boxMin.x, xhi = region.boxMax.x, ylo = region.boxMin.y, yhi = region.boxMax.y;
    }
    // Cells are aligned with the inlet plane and centred on the region's axis in x and y.
    const double cx = 0.5 * (xlo + xhi), cy = 0.5 * (ylo + yhi);
    const int nx = int(std::ceil(0.5 * (xhi - xlo) / h - 1e-9)), ny = int(std::ceil(0.5 * (yhi - ylo) / h - 1e-9));
    mOrigin = {cx, cy, region.zMin};
    mK0 = 0;
    mLayers = int(std::ceil((region.zMax - region.zMin) / h - 1e-9));

    // The cross-section's cells, then the same pattern on every layer.
    std::vector<std::pair<std::array<int, 2>, double>> section;
    for (int i = -nx; i < nx; ++i)
        for (int j = -ny; j < ny; ++j) {
            const double x0 = cx + i * h, y0 = cy + j * h;
            const double f = openArea(region, x0, x0 + h, y0, y0 + h);
            if (f > kMinOpen) section.push_back({{i, j}, std::min(1.0, f)});
        }
    if (section.empty()) throw std::invalid_argument("fluid grid: the cross-section holds no cell");
    mNx = nx, mNy = ny, mPerLayer = std::int32_t(section.size());
    mSection.assign(std::size_t(4 * nx * ny), -1);
    for (std::size_t s = 0; s < section.size(); ++s)
        mSection[std::size_t((section[s].first[0] + nx) * 2 * ny + section[s].first[1] + ny)] = std::int32_t(s);

    auto grid = openvdb::Int32Grid::create(-1);
    auto acc = grid->getAccessor();
    for (int k = 0; k < mLayers; ++k) {
        const double fz = layerHeight(k) / h;
        for (const auto& [ij, f] : section) {
            acc.setValue(openvdb::Coord(ij[0], ij[1], k), std::int32_t(mIjk.size()));
            mIjk.push_back({ij[0], ij[1], k});
            mOpen.push_back(f * fz);
        }
    }
    mIndex = std::make_unique<Index>(grid);

    static constexpr int dir[6][3] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
    mNeighbors.resize(mIjk.size());
    mFace.resize(mIjk.size());
    for (std::size_t c = 0; c < mIjk.size(); ++c)
        for (int f = 0; f < 6; ++f) {
            const auto& q = mIjk[c];
            const std::int32_t n = findInTree(q[0] + dir[f][0], q[1] + dir[f][1], q[2] + dir[f][2]);
            mNeighbors[c][std::size_t(f)] = n;
            // A face's open fraction: the smaller of the two cells' cross-section fractions
            // (exact for axial faces, a close bound for the lateral faces of cut cells).
            double open = 0.0;
            if (n >= 0) {
                const double fc = mOpen[c] * h / layerHeight(q[2] - mK0);
                const double fn = mOpen[std::size_t(n)] * h / layerHeight(mIjk[std::size_t(n)][2] - mK0);
                open = f >= 4 ? std::min(fc, fn) : std::min(fc, fn) * layerHeight(q[2] - mK0) / h;
            }
            mFace[c][std::size_t(f)] = open;
        }
}

Grid::~Grid() = default;
Grid::Grid(Grid&&) noexcept = default;

double Grid::layerHeight(int l) const { return std::min(mH, mRegion.zMax - layerBottom(l)); }

std::int32_t Grid::findInTree(int i, int j, int k) const { return mIndex->access.getValue(openvdb::Coord(i, j, k)); }

std::array<int, 3> Grid::cellOf(const Vec3& p) const
{
    return {int(std::floor((p.x - mOrigin.x) / mH)), int(std::floor((p.y - mOrigin.y) / mH)),
            int(std::floor((p.z - mOrigin.z) / mH))};
}

Vec3 Grid::cellLow(const std::array<int, 3>& q) const
{
    return {mOrigin.x + q[0] * mH, mOrigin.y + q[1] * mH, mOrigin.z + q[2] * mH};
}

Vec3 Grid::center(std::size_t c) const { return cellLow(mIjk[c]) + Vec3{0.5 * mH, 0.5 * mH, 0.5 * mH}; }

} // namespace pellet::fluid
