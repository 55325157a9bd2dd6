#include "pellet/fluid/grid.hpp"

#include "geometry.hpp"

#include <openvdb/openvdb.h>

#include <algorithm>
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

bool Region::contains(const Vec3& p) const
{
    if (!periodic[2] && (p.z < zMin || p.z > zMax)) return false;
    if (shape == Shape::Cylinder) {
        const double dx = p.x - centerX, dy = p.y - centerY;
        return dx * dx + dy * dy <= radius * radius;
    }
    return (periodic[0] || (p.x >= boxMin.x && p.x <= boxMax.x)) &&
           (periodic[1] || (p.y >= boxMin.y && p.y <= boxMax.y));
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

/// Length inside the region's cross-section of the segment {x = at, y in [a, b]} (alongX:
/// the line x = at) or {y = at, x in [a, b]}.
double openLength(const Region& r, double at, double a, double b, bool alongX)
{
    double lo, hi;
    if (r.shape == Region::Shape::Cylinder) {
        const double off = at - (alongX ? r.centerX : r.centerY), centre = alongX ? r.centerY : r.centerX;
        if (std::abs(off) >= r.radius) return 0.0;
        const double half = std::sqrt(r.radius * r.radius - off * off);
        lo = centre - half, hi = centre + half;
    } else {
        lo = alongX ? r.boxMin.y : r.boxMin.x, hi = alongX ? r.boxMax.y : r.boxMax.x;
    }
    return std::max(0.0, std::min(b, hi) - std::max(a, lo));
}

/// The cells must tile a periodic width exactly: an even number of them, centred on the axis.
void checkPeriodicTiling(const Region& region, double widthX, double widthY, double h)
{
    if (region.shape != Region::Shape::Box)
        throw std::invalid_argument("fluid grid: only a box region can be periodic");
    for (int k = 0; k < 2; ++k) {
        const double width = k == 0 ? widthX : widthY, cells = width / h;
        if (region.periodic[std::size_t(k)] &&
            (std::abs(cells - std::round(cells)) > 1e-6 || int(std::round(cells)) % 2 != 0))
            throw std::invalid_argument(
                std::string("fluid grid: a periodic box needs an even number of cells across ") + (k == 0 ? "x" : "y") +
                " (width " + std::to_string(width) + " m, cell " + std::to_string(h) + " m)");
    }
}

} // namespace

Grid::Grid(const Region& region, double requested) : mRegion(region), mH(requested)
{
    static const bool initialized = [] {
        openvdb::initialize();
        return true;
    }();
    (void)initialized;
    if (!(requested > 0.0) || !(region.zMax > region.zMin))
        throw std::invalid_argument("fluid grid: empty region or cell size");
    // Whole layers from inlet to outlet: the cell size is reduced to the nearest that divides
    // the height (so that every cell centre and the outlet are where the stencils assume).
    mLayers = int(std::ceil((region.zMax - region.zMin) / requested - 1e-9));
    mH = (region.zMax - region.zMin) / mLayers;
    const double h = mH;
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
    mWraps = region.periodic[0] || region.periodic[1] || region.periodic[2];
    if (mWraps) checkPeriodicTiling(region, xhi - xlo, yhi - ylo, h);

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
        for (const auto& [ij, f] : section) {
            acc.setValue(openvdb::Coord(ij[0], ij[1], k), std::int32_t(mIjk.size()));
            mIjk.push_back({ij[0], ij[1], k});
            mOpen.push_back(f);
        }
    }
    mIndex = std::make_unique<Index>(grid);

    connectCells();
    computeWalls(nx, ny);
}

/// Each cell's six neighbours (found in the tree, wrapped on periodic axes) and the open
/// fraction of each face.
void Grid::connectCells()
{
    const double h = mH;
    static constexpr int dir[6][3] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
    mNeighbors.resize(mIjk.size());
    mNeighborsOrSelf.resize(mIjk.size());
    mFace.resize(mIjk.size());
    for (std::size_t c = 0; c < mIjk.size(); ++c)
        for (int f = 0; f < 6; ++f) {
            const auto& q = mIjk[c];
            int a = q[0] + dir[f][0], b = q[1] + dir[f][1], z = q[2] + dir[f][2];
            if (mWraps) wrap(a, b, z);
            const std::int32_t n = findInTree(a, b, z);
            mNeighbors[c][std::size_t(f)] = n;
            mNeighborsOrSelf[c][std::size_t(f)] = n >= 0 ? std::uint32_t(n) : std::uint32_t(c);
            // A face's open fraction: axial faces are open where the cross-section is (the
            // cell's own fraction); a lateral face is a segment of the cross-section's boundary
            // line times the layer height, open where the segment is inside the region.
            double open = 0.0;
            if (n >= 0) {
                const Vec3 lo = cellLow(q);
                if (f >= 4)
                    open = mOpen[c];
                else if (f < 2)
                    open = openLength(mRegion, lo.x + (f == 1 ? h : 0.0), lo.y, lo.y + h, true) / h;
                else
                    open = openLength(mRegion, lo.y + (f == 3 ? h : 0.0), lo.x, lo.x + h, false) / h;
            }
            mFace[c][std::size_t(f)] = open;
        }
}

/// The lateral wall's area and distance per cell. The cylinder's circle is walked in 2^16
/// equal arcs, each put in the cell of its midpoint (arc lengths exact to about 1e-4 of a
/// cell's share); a box's walls are the faces on its sides.
void Grid::computeWalls(int nx, int ny)
{
    const std::size_t perLayer = std::size_t(mPerLayer);
    std::vector<double> arc(perLayer, 0.0), distance(perLayer, mH);
    const double cx = mOrigin.x, cy = mOrigin.y;
    auto sectionIndex = [&](double x, double y) -> std::int32_t {
        const int i = int(std::floor((x - cx) / mH)), j = int(std::floor((y - cy) / mH));
        const int a = i + nx, b = j + ny;
        if (a < 0 || b < 0 || a >= 2 * nx || b >= 2 * ny) return -1;
        return mSection[std::size_t(a * 2 * ny + b)];
    };
    if (mRegion.shape == Region::Shape::Cylinder) {
        const int n = 1 << 16;
        const double R = mRegion.radius, piece = 2.0 * std::numbers::pi * R / n;
        for (int k = 0; k < n; ++k) {
            const double phi = 2.0 * std::numbers::pi * (k + 0.5) / n;
            // just inside the wall, so that the arc lands in an active cell
            const auto s = sectionIndex(mRegion.centerX + (R - 1e-9) * std::cos(phi),
                                        mRegion.centerY + (R - 1e-9) * std::sin(phi));
            if (s >= 0) arc[std::size_t(s)] += piece;
        }
        for (std::size_t s = 0; s < perLayer; ++s) {
            const Vec3 c = center(s);
            distance[s] = std::hypot(c.x - mRegion.centerX, c.y - mRegion.centerY);
            distance[s] = std::clamp(R - distance[s], 0.1 * mH, mH);
        }
    } else {
        for (std::size_t s = 0; s < perLayer; ++s) {
            for (int f = 0; f < 4; ++f)
                if (mNeighbors[s][std::size_t(f)] < 0) arc[s] += mH;
            distance[s] = 0.5 * mH;
        }
    }
    mWallArea.resize(mIjk.size());
    mWallDistance.resize(mIjk.size());
    for (std::size_t c = 0; c < mIjk.size(); ++c) {
        mWallArea[c] = arc[c % perLayer] * mH;
        mWallDistance[c] = distance[c % perLayer];
    }
}

Grid::~Grid() = default;
Grid::Grid(Grid&&) noexcept = default;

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
