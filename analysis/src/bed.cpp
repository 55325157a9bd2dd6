#include "pellet/analysis/bed.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace pellet::analysis {

BedHeightDefinition BedHeightDefinition::parse(const std::string& text)
{
    BedHeightDefinition d;
    const auto colon = text.find(':');
    const std::string name = text.substr(0, colon);
    if (name == "max_top") {
        d.kind = MaxTop;
        return d;
    }
    if (name != "top_fraction" && name != "quantile")
        throw AnalysisError("bed height definition '" + text + "': use max_top, top_fraction:F or quantile:Q");
    d.kind = name == "quantile" ? Quantile : TopFraction;
    d.fraction = name == "quantile" ? 0.9 : 0.05;
    if (colon != std::string::npos) {
        try {
            std::size_t used = 0;
            d.fraction = std::stod(text.substr(colon + 1), &used);
            if (used != text.size() - colon - 1) throw std::invalid_argument("trailing text");
        } catch (const std::exception&) {
            throw AnalysisError("bed height definition '" + text + "': the value after ':' must be a number");
        }
    }
    if (!(d.fraction > 0.0 && d.fraction <= 1.0))
        throw AnalysisError("bed height definition '" + text + "': the fraction must be in (0, 1]");
    return d;
}

std::string BedHeightDefinition::describe() const
{
    std::ostringstream s;
    if (kind == MaxTop)
        s << "max(z + r)";
    else if (kind == TopFraction)
        s << "mean z + r of the highest " << 100 * fraction << " % of the particles";
    else
        s << "height below which " << 100 * fraction << " % of the particle centres lie";
    return s.str();
}

double bottomLevel(const std::vector<WallInfo>& walls)
{
    for (const auto& w : walls)
        if (w.type == "plane" && w.normal.z > 0.9) return w.point.z;
    return 0.0;
}

double bedHeight(const Snapshot& s, const BedHeightDefinition& d, double bottom)
{
    const std::size_t n = s.position.size();
    if (n == 0) return 0.0;
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i)
        v[i] = s.position[i].z + (d.kind == BedHeightDefinition::Quantile ? 0.0 : s.radius[i]);
    std::sort(v.begin(), v.end());
    if (d.kind == BedHeightDefinition::MaxTop) return v.back() - bottom;
    if (d.kind == BedHeightDefinition::Quantile) {
        // Linear interpolation between order statistics (position q (n - 1)).
        const double at = d.fraction * double(n - 1);
        const std::size_t lo = std::size_t(std::floor(at));
        const std::size_t hi = std::min(lo + 1, n - 1);
        return v[lo] + (at - double(lo)) * (v[hi] - v[lo]) - bottom;
    }
    const std::size_t top = std::max<std::size_t>(1, std::size_t(std::llround(d.fraction * double(n))));
    double sum = 0.0;
    for (std::size_t k = n - top; k < n; ++k) sum += v[k];
    return sum / double(top) - bottom;
}

MeanStd meanStd(const std::vector<double>& values)
{
    MeanStd m;
    m.samples = values.size();
    if (values.empty()) return m;
    for (double x : values) m.mean += x / double(values.size());
    double var = 0.0;
    for (double x : values) var += (x - m.mean) * (x - m.mean);
    m.std = values.size() > 1 ? std::sqrt(var / double(values.size() - 1)) : 0.0;
    return m;
}

WallLoads wallLoads(const OutputFile& f, double from)
{
    const auto& s = f.wallSeries();
    std::vector<double> zb, nw, tw, zw;
    for (std::size_t k = 0; k < s.time.size(); ++k) {
        if (s.time[k] < from) continue;
        double bottom = 0.0, normal = 0.0, vertical = 0.0;
        Vec3 tangential;
        for (std::size_t w = 0; w < f.walls().size(); ++w) {
            const WallInfo& info = f.walls()[w];
            if (info.type == "plane" && info.normal.z > 0.9) {
                bottom -= (s.normal[k][w] + s.tangential[k][w]).z;
            } else if (info.type == "cylinder") {
                normal += s.normalMagnitude[k][w];
                tangential -= s.tangential[k][w];
                vertical -= (s.normal[k][w] + s.tangential[k][w]).z;
            }
        }
        zb.push_back(bottom);
        nw.push_back(normal);
        tw.push_back(norm(tangential));
        zw.push_back(vertical);
    }
    return {meanStd(zb), meanStd(nw), meanStd(tw), meanStd(zw)};
}

} // namespace pellet::analysis
