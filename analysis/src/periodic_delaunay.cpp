// The only translation unit that includes CGAL (it is heavy to compile, build-notes section 5).
// Periodic in x only: the points are triangulated together with their images shifted by one
// period to either side (CGAL's Delaunay_triangulation_2), and the neighbours of the original
// points are mapped back to them. CGAL's Periodic_2 triangulation is periodic in both
// directions, and a tall box with an empty band to imitate a free z would keep it in its
// 9-sheeted covering.

#include "pellet/analysis/shell.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>

namespace pellet::analysis {

std::vector<std::vector<std::uint32_t>> periodicDelaunay(const std::vector<std::array<double, 2>>& points, double px)
{
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K>;
    using Tds = CGAL::Triangulation_data_structure_2<Vb>;
    using Triangulation = CGAL::Delaunay_triangulation_2<K, Tds>;

    const auto n = std::uint32_t(points.size());
    std::vector<std::pair<K::Point_2, std::uint32_t>> all;
    all.reserve(3 * n);
    for (int image = 0; image < 3; ++image) // 0: the points, 1: shifted by -px, 2: by +px
        for (std::uint32_t i = 0; i < n; ++i)
            all.emplace_back(K::Point_2(points[i][0] + (image == 0   ? 0.0
                                                        : image == 1 ? -px
                                                                     : px),
                                        points[i][1]),
                             image * n + i);
    Triangulation t(all.begin(), all.end());
    std::vector<std::vector<std::uint32_t>> neighbors(n);
    for (auto e = t.finite_edges_begin(); e != t.finite_edges_end(); ++e) {
        const auto a = e->first->vertex(Triangulation::ccw(e->second))->info();
        const auto b = e->first->vertex(Triangulation::cw(e->second))->info();
        if (a < n) neighbors[a].push_back(b % n);
        if (b < n) neighbors[b].push_back(a % n);
    }
    for (auto& list : neighbors) {
        std::sort(list.begin(), list.end());
        list.erase(std::unique(list.begin(), list.end()), list.end());
    }
    return neighbors;
}

} // namespace pellet::analysis
