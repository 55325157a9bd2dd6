#include "analyze.hpp"
#include "command_line.hpp"
#include "summary_columns.hpp"

#include "json.hpp"
#include "write_whole.hpp"

#include "pellet/analysis/bed.hpp"
#include "pellet/analysis/profiles.hpp"
#include "pellet/analysis/regime.hpp"
#include "pellet/analysis/shell.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <numbers>
#include <sstream>
#include <unordered_map>

namespace pellet::cli {

namespace {

using namespace pellet::analysis;

/// What every section reads: the file, its snapshots and the window.
struct Run {
    explicit Run(const OutputFile& f) : file(f) {}
    const OutputFile& file;
    std::vector<Snapshot> window;         ///< the snapshots of the averaging window, in time order
    std::vector<std::size_t> windowIndex; ///< their indices in the file
    /// Per snapshot of the file, computed as it is read (each snapshot is read once).
    std::vector<double> times, heights, temperature, wallShare;
    double from = 0.0, bottom = 0.0, weight = 0.0, diameter = 0.0;
    const WallInfo* cylinder = nullptr; ///< the vertical pipe wall, if any
};

/// The numbers of the one-row summary, by column (summaryColumns()); absent ones stay empty.
using Summary = std::map<std::string, std::string>;

std::string text(double v)
{
    if (!std::isfinite(v)) return "";
    std::ostringstream s;
    s << std::setprecision(8) << v;
    return s.str();
}

void writeHeightAndLoads(const Run& run, const AnalyzeOptions& o, const BedHeightDefinition& def, std::ostream& md,
                         std::ostream& js, Summary& sum)
{
    const Snapshot& last = run.window.back();
    std::vector<double> inWindow;
    for (std::size_t k = 0; k < run.heights.size(); ++k)
        if (run.times[k] >= run.from) inWindow.push_back(run.heights[k]);
    const MeanStd h = meanStd(inWindow);
    const WallLoads loads = wallLoads(run.file, run.from);
    const double support = loads.bottomVertical.mean + loads.wallVertical.mean;
    sum["H"] = text(h.mean), sum["H_std"] = text(h.std), sum["support_over_weight"] = text(support / run.weight);
    sum["F_zb"] = text(loads.bottomVertical.mean), sum["F_nw"] = text(loads.wallNormal.mean);
    sum["F_tw"] = text(loads.wallTangential.mean), sum["F_zw"] = text(loads.wallVertical.mean);
    md << std::setprecision(6) << "# Analysis of " << o.path << "\n\n"
       << (run.file.status() == "completed"
               ? ""
               : "- a run that did not complete (" + run.file.status() + "): up to its last snapshot\n")
       << "- particles: " << last.id.size() << ", snapshots: " << run.file.snapshotCount()
       << ", last at t = " << last.time << " s; averages over t >= " << run.from << " s\n"
       << "- bed height (" << def.describe() << ", above z = " << run.bottom << " m): " << h.mean << " m, std " << h.std
       << " m over " << h.samples << " snapshots\n"
       << "- bottom support F_zb: " << loads.bottomVertical.mean << " N (std " << loads.bottomVertical.std << ")\n"
       << "- lateral wall: F_nw " << loads.wallNormal.mean << " N (std " << loads.wallNormal.std << "), F_tw "
       << loads.wallTangential.mean << " N (std " << loads.wallTangential.std << "), F_zw " << loads.wallVertical.mean
       << " N (std " << loads.wallVertical.std << ")\n"
       << "- " << (o.fluidDensity > 0.0 ? "buoyant " : "") << "weight of the bed (g = " << o.gravity << " m/s^2, fluid "
       << o.fluidDensity << " kg/m^3): " << run.weight << " N; (F_zb + F_zw) / weight = " << support / run.weight
       << "\n";
    js << std::setprecision(8) << "{\"file\":" << json(o.path) << ",\"status\":" << json(run.file.status())
       << ",\"particles\":" << last.id.size() << ",\"time\":" << last.time << ",\"window_from\":" << run.from
       << ",\"mean_diameter\":" << run.diameter << ",\"bed_height\":{\"definition\":" << json(def.describe())
       << ",\"mean\":" << h.mean << ",\"std\":" << h.std << ",\"samples\":" << h.samples << ",\"time\":";
    jsonList(js, run.times);
    js << ",\"height\":";
    jsonList(js, run.heights);
    js << "},\"F_zb\":{\"mean\":" << loads.bottomVertical.mean << ",\"std\":" << loads.bottomVertical.std << "}"
       << ",\"F_nw\":{\"mean\":" << loads.wallNormal.mean << ",\"std\":" << loads.wallNormal.std << "}"
       << ",\"F_tw\":{\"mean\":" << loads.wallTangential.mean << ",\"std\":" << loads.wallTangential.std << "}"
       << ",\"F_zw\":{\"mean\":" << loads.wallVertical.mean << ",\"std\":" << loads.wallVertical.std << "}"
       << ",\"weight\":" << run.weight << ",\"support_over_weight\":" << support / run.weight;
    js << ",\"positions\":[";
    for (std::size_t i = 0; i < last.position.size(); ++i)
        js << (i ? "," : "") << "[" << last.position[i].x << "," << last.position[i].y << "," << last.position[i].z
           << "," << last.radius[i] << "]";
    js << "]";
}

void writeShell(const Run& run, double tolerance, std::ostream& md, std::ostream& js, Summary& sum)
{
    const Snapshot& last = run.window.back();
    const WallInfo& cyl = *run.cylinder;
    const ShellPoints shell = unwrapShell(last, cyl, tolerance);
    const ShellTessellation t = tessellate(shell);
    const ShellStatistics& st = t.stats;
    sum["psi6"] = text(st.meanPsi6), sum["shell_six"] = text(st.fraction6);
    md << "- shell (centres within " << tolerance << " m of r = " << shell.shellRadius << " m): " << shell.point.size()
       << " particles, " << st.cells << " away from the edges: 5/6/7 neighbours " << st.fraction5 << " / "
       << st.fraction6 << " / " << st.fraction7 << " (other " << st.fractionOther << "), mean psi6 " << st.meanPsi6
       << ", defect density " << st.defectDensity << " 1/m^2\n";
    js << ",\"shell\":{\"radius\":" << shell.shellRadius << ",\"period\":" << shell.period
       << ",\"tolerance\":" << tolerance << ",\"fraction5\":" << st.fraction5 << ",\"fraction6\":" << st.fraction6
       << ",\"fraction7\":" << st.fraction7 << ",\"fraction_other\":" << st.fractionOther
       << ",\"mean_psi6\":" << st.meanPsi6 << ",\"defect_density\":" << st.defectDensity << ",\"points\":[";
    std::unordered_map<std::uint32_t, std::size_t> shellIndex;
    for (std::size_t i = 0; i < shell.point.size(); ++i) {
        shellIndex[shell.id[i]] = i;
        const ShellCell& c = t.cells[i];
        js << (i ? "," : "") << "{\"s\":" << shell.point[i][0] << ",\"z\":" << shell.point[i][1]
           << ",\"n\":" << c.neighbors.size() << ",\"edge\":" << (c.edge ? "true" : "false") << ",\"psi6\":" << c.psi6
           << ",\"bond_angles\":";
        jsonList(js, c.bondAngles);
        js << ",\"cell\":[";
        for (std::size_t k = 0; k < c.cell.size(); ++k)
            js << (k ? "," : "") << "[" << c.cell[k][0] << "," << c.cell[k][1] << "]";
        js << "]}";
    }
    // Force chains between shell particles, and each shell particle's load from the pipe wall.
    const Contacts contacts = run.file.contacts(run.file.snapshotCount() - 1);
    js << "],\"chains\":[";
    bool first = true;
    for (std::size_t k = 0; k < contacts.idA.size(); ++k) {
        auto a = shellIndex.find(contacts.idA[k]), b = shellIndex.find(contacts.idB[k]);
        if (a == shellIndex.end() || b == shellIndex.end()) continue;
        js << (first ? "" : ",") << "[" << a->second << "," << b->second << "," << norm(contacts.force[k]) << "]";
        first = false;
    }
    const std::size_t cylIndex = std::size_t(run.cylinder - run.file.walls().data());
    js << "],\"wall_force\":[";
    first = true;
    for (std::size_t k = 0; k < contacts.wallId.size(); ++k) {
        auto a = shellIndex.find(contacts.wallId[k]);
        if (a == shellIndex.end() || contacts.wall[k] != cylIndex) continue;
        js << (first ? "" : ",") << "[" << a->second << "," << norm(contacts.wallForce[k]) << "]";
        first = false;
    }
    js << "]}";
    if (run.window.size() < 2) return;
    RegimeInputs in;
    in.shellTolerance = tolerance;
    const Regime r = classify(run.window, cyl, run.bottom, in);
    sum["regime"] = r.name, sum["chi"] = text(r.structureIndex);
    md << "- structure index chi = " << r.structureIndex << " (caged in a static wall layer: " << r.cagedFraction
       << "), mobility " << r.mobility << " (" << r.mobilityMin << " to " << r.mobilityMax << "), hollowness "
       << r.hollowness << "\n- regime: **" << r.name << "** (" << r.reason << ")\n";
    js << ",\"regime\":{\"name\":" << json(r.name) << ",\"reason\":" << json(r.reason)
       << ",\"chi\":" << r.structureIndex << ",\"caged_fraction\":" << r.cagedFraction << ",\"mobility\":" << r.mobility
       << ",\"mobility_min\":" << r.mobilityMin << ",\"mobility_max\":" << r.mobilityMax
       << ",\"hollowness\":" << r.hollowness << "}";
}

double windowMean(const std::vector<double>& t, const std::vector<double>& v, double from)
{
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < t.size() && k < v.size(); ++k)
        if (t[k] >= from && std::isfinite(v[k])) sum += v[k], ++n;
    return n ? sum / double(n) : std::nan("");
}

/// The time series of support: dp A / W' (the fluid's pressure drop, when there is one) and
/// the bottom's and the lateral wall's vertical support over W', thinned to at most 2000 rows.
void writeSupportSeries(const Run& run, std::ostream& md, std::ostream& js, Summary& sum)
{
    const WallSeries& s = run.file.wallSeries();
    const std::vector<double> dp = run.file.series("probes/fluid/pressure_drop");
    const double area = run.cylinder ? std::numbers::pi * run.cylinder->radius * run.cylinder->radius : 0.0;
    std::vector<double> t, dpShare, bottomShare, wallShare;
    const std::size_t stride = std::max<std::size_t>(1, s.time.size() / 2000);
    for (std::size_t k = 0; k < s.time.size(); k += stride) {
        double bottom = 0.0, wall = 0.0;
        for (std::size_t w = 0; w < run.file.walls().size(); ++w) {
            const WallInfo& info = run.file.walls()[w];
            const double z = (s.normal[k][w] + s.tangential[k][w]).z;
            if (info.type == "plane" && info.normal.z > 0.9) bottom -= z;
            if (info.type == "cylinder") wall -= z;
        }
        t.push_back(s.time[k]);
        bottomShare.push_back(bottom / run.weight);
        wallShare.push_back(wall / run.weight);
        dpShare.push_back(dp.empty() || area == 0.0 ? std::nan("") : dp[k] * area / run.weight);
    }
    const double dpMean = windowMean(t, dpShare, run.from);
    sum["dp_over_weight"] = text(dpMean);
    md << "- support of the weight W' (buoyant with --fluid-density) over the window: bottom "
       << windowMean(t, bottomShare, run.from) << ", lateral wall " << windowMean(t, wallShare, run.from);
    if (std::isfinite(dpMean)) md << ", fluid dp A / W' " << dpMean;
    md << "\n";
    js << ",\"support\":{\"time\":";
    jsonList(js, t);
    js << ",\"dp_over_weight\":";
    jsonList(js, dpShare);
    js << ",\"bottom_share\":";
    jsonList(js, bottomShare);
    js << ",\"wall_share\":";
    jsonList(js, wallShare);
    js << "}";
}

/// Granular temperature and the wall layer's share, one value per snapshot of the whole run;
/// the radial and axial distributions of the centres over the window.
void writeBedStructure(const Run& run, std::ostream& md, std::ostream& js)
{
    // The time series' samples when the output has them (every timeseries_interval), else the
    // snapshots' (outputs written before the column existed).
    const std::vector<double> series = run.file.series("granular_temperature");
    std::vector<double> tTime = run.times, tValue = run.temperature;
    if (!series.empty()) {
        const std::vector<double>& all = run.file.wallSeries().time;
        const std::size_t stride = std::max<std::size_t>(1, all.size() / 2000);
        tTime.clear(), tValue.clear();
        for (std::size_t k = 0; k < all.size(); k += stride) tTime.push_back(all[k]), tValue.push_back(series[k]);
    }
    const double tMean = windowMean(tTime, tValue, run.from);
    md << "- granular temperature (1/3) <|v - <v>|^2>: " << tMean << " m^2/s^2 over the window (rms velocity "
       << std::sqrt(tMean) << " m/s)\n";
    js << ",\"granular_temperature\":{\"mean\":";
    jsonNumber(js, tMean);
    js << ",\"time\":";
    jsonList(js, tTime);
    js << ",\"value\":";
    jsonList(js, tValue);
    js << "}";
    if (!run.cylinder) return;
    const RadialDistribution rd = radialDistribution(run.window, *run.cylinder);
    double top = 0.0;
    for (const Snapshot& s : run.window)
        for (std::size_t i = 0; i < s.position.size(); ++i) top = std::max(top, s.position[i].z + s.radius[i]);
    const AxialProfile ax =
        axialSolidFraction(run.window, *run.cylinder, run.bottom, 0.5 * run.diameter, top - run.bottom + run.diameter);
    md << "- centres in the wall layer (r > " << rd.wallLayerFrom << " m): " << rd.wallLayer
       << " of the particles over the window\n";
    js << ",\"wall_layer\":{\"from\":" << rd.wallLayerFrom << ",\"mean\":" << rd.wallLayer << ",\"value\":";
    jsonList(js, run.wallShare);
    js << "},\"radial_distribution\":{\"radius\":";
    jsonList(js, rd.radius);
    js << ",\"density\":";
    jsonList(js, rd.density);
    js << ",\"pipe_radius\":" << run.cylinder->radius << "},\"axial_solid_fraction\":{\"height\":";
    jsonList(js, ax.height);
    js << ",\"value\":";
    jsonList(js, ax.solidFraction);
    js << "}";
}

/// The fluid over the bed, from the snapshots of the window that carry the fluid's cells:
/// radial profiles (averaged) and the void fraction of each particle's centre cell.
void writeFluid(const Run& run, std::ostream& md, std::ostream& js)
{
    if (!run.cylinder) return;
    std::vector<double> seen;
    FluidRadialProfile mean;
    std::size_t used = 0;
    for (std::size_t i = 0; i < run.window.size(); ++i) {
        const std::size_t k = run.windowIndex[i];
        FluidSnapshot fluid;
        if (!run.file.fluidFields(k, fluid)) continue;
        const Snapshot& s = run.window[i];
        const double top = run.bottom + run.heights[k];
        // One radial bin per cell width across the radius (at least two).
        const double h = std::cbrt(*std::max_element(fluid.volume.begin(), fluid.volume.end()));
        const std::size_t bins = std::max<std::size_t>(2, std::size_t(run.cylinder->radius / h));
        const FluidRadialProfile p = fluidRadialProfile(fluid, s, *run.cylinder, run.bottom, top, bins);
        if (used++ == 0)
            mean = p;
        else
            for (std::size_t b = 0; b < p.radius.size(); ++b) {
                mean.voidFraction[b] += p.voidFraction[b];
                mean.axialVelocity[b] += p.axialVelocity[b];
                mean.slip[b] += p.slip[b];
            }
        const std::vector<double> e = voidFractionAtCentres(fluid, s);
        seen.insert(seen.end(), e.begin(), e.end());
    }
    if (used == 0) return;
    for (std::size_t b = 0; b < mean.radius.size(); ++b) {
        mean.voidFraction[b] /= double(used);
        mean.axialVelocity[b] /= double(used);
        mean.slip[b] /= double(used);
    }
    std::size_t below = 0, finite = 0;
    for (double e : seen)
        if (std::isfinite(e)) ++finite, below += e < 0.8;
    const double share = finite ? double(below) / double(finite) : std::nan("");
    const double clipped =
        windowMean(run.file.wallSeries().time, run.file.series("probes/fluid/clipped_cells"), run.from);
    md << "- fluid over the bed (" << used << " snapshots with cells): void fraction from the axis to the wall";
    for (double e : mean.voidFraction) md << " " << std::setprecision(3) << e;
    md << "; axial velocity [m/s]";
    for (double u : mean.axialVelocity) md << " " << u;
    md << std::setprecision(6) << "\n- void fraction of the particles' centre cells: below 0.8 (Gidaspow's Ergun "
       << "branch) for " << share << " of them; clipped cells per fluid step " << clipped << "\n";
    js << ",\"fluid\":{\"snapshots\":" << used << ",\"radius\":";
    jsonList(js, mean.radius);
    js << ",\"void_fraction\":";
    jsonList(js, mean.voidFraction);
    js << ",\"axial_velocity\":";
    jsonList(js, mean.axialVelocity);
    js << ",\"slip\":";
    jsonList(js, mean.slip);
    js << ",\"seen_void_fraction\":";
    jsonList(js, seen);
    js << ",\"share_below_0_8\":";
    jsonNumber(js, share);
    js << ",\"clipped_cells\":";
    jsonNumber(js, clipped);
    js << "}";
}

} // namespace

int analyze(const AnalyzeOptions& o)
{
    const OutputFile f(o.path, o.partial ? OutputFile::Accept::Closed : OutputFile::Accept::Completed);
    const BedHeightDefinition def = BedHeightDefinition::parse(o.heightDefinition);
    Run run{f};
    run.bottom = bottomLevel(f.walls());
    const auto cyl = std::find_if(f.walls().begin(), f.walls().end(),
                                  [](const WallInfo& w) { return w.type == "cylinder" && std::abs(w.axis.z) > 0.999; });
    if (cyl != f.walls().end()) run.cylinder = &*cyl;
    const std::size_t count = f.snapshotCount();
    const Snapshot last = f.snapshot(count - 1);
    run.from = last.time - o.window;
    for (std::size_t k = 0; k < count; ++k) {
        Snapshot s = k + 1 == count ? last : f.snapshot(k);
        run.times.push_back(s.time);
        run.heights.push_back(bedHeight(s, def, run.bottom));
        run.temperature.push_back(granularTemperature(s));
        run.wallShare.push_back(run.cylinder ? wallLayerFraction(s, *run.cylinder) : std::nan(""));
        if (s.time >= run.from) run.window.push_back(std::move(s)), run.windowIndex.push_back(k);
    }
    if (run.window.size() < 2 && count >= 2)
        run.window = {f.snapshot(count - 2), last}, run.windowIndex = {count - 2, count - 1};
    for (std::size_t i = 0; i < last.mass.size(); ++i) { // buoyant weight: m g (1 - rho_f / rho_p)
        const double volume = 4.0 / 3.0 * std::numbers::pi * std::pow(last.radius[i], 3);
        run.weight += o.gravity * (last.mass[i] - o.fluidDensity * volume);
        run.diameter += 2.0 * last.radius[i] / double(last.radius.size());
    }

    std::ostringstream md, js, csv;
    Summary sum;
    writeHeightAndLoads(run, o, def, md, js, sum);
    if (run.cylinder) writeShell(run, o.shellTolerance > 0.0 ? o.shellTolerance : 0.25 * run.diameter, md, js, sum);
    writeSupportSeries(run, md, js, sum);
    writeBedStructure(run, md, js);
    writeFluid(run, md, js);
    js << ",\"summary\":{";
    for (std::size_t k = 0; k < summaryColumns().size(); ++k) {
        const std::string& c = summaryColumns()[k];
        const std::string& v = sum[c];
        csv << (k ? "," : "") << c;
        js << (k ? "," : "") << json(c) << ":" << (v.empty() ? "null" : c == "regime" ? json(v) : v);
    }
    js << "}}\n";
    csv << "\n";
    for (std::size_t k = 0; k < summaryColumns().size(); ++k) csv << (k ? "," : "") << sum[summaryColumns()[k]];
    csv << "\n";
    std::cout << md.str();
    writeWholeFile(o.path + ".analysis.md", md.str());
    writeWholeFile(o.path + ".analysis.json", js.str());
    writeWholeFile(o.path + ".analysis.csv", csv.str());
    if (!o.plots) return 0;
    const auto script = executableDir() / "analyze_plots.py";
    const std::string cmd =
        "MPLBACKEND=Agg /usr/bin/python3 '" + script.string() + "' '" + o.path + ".analysis.json' '" + o.path + "'";
    if (std::system(cmd.c_str()) != 0) {
        std::cerr << "error: the plot script failed: " << cmd << std::endl;
        return 1;
    }
    return 0;
}

} // namespace pellet::cli
