#include "fluid_cases.hpp"

#include "pellet/engine/run.hpp"
#include "scene.hpp"
#include "session.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace pellet::fluidcases {

namespace {

std::string referenceScene()
{
    const std::string path = std::string(PELLET_SOURCE_DIR) + "/scenarios/cases/fluidized_bed.toml";
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot read");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

void replace(std::string& text, const std::string& from, const std::string& to)
{
    const auto at = text.find(from);
    if (at == std::string::npos) throw std::runtime_error("reference scene changed: no '" + from + "'");
    text.replace(at, from.size(), to);
}

std::string number(double v)
{
    std::ostringstream s;
    s.precision(10);
    s << v;
    return s.str();
}

/// Sets a key of the [fluid] table: an existing line is replaced, else the key follows `model`.
void setFluidKey(std::string& text, const std::string& key, const std::string& value)
{
    const auto fluid = text.find("[fluid]");
    const auto at = text.find("\n" + key + " = ", fluid);
    if (at != std::string::npos) text.erase(at + 1, text.find('\n', at + 1) - at);
    const auto model = text.find('\n', text.find("\nmodel = ", fluid) + 1);
    text.insert(model + 1, key + " = " + value + "\n");
}

std::string variantScene(const BedVariant& v)
{
    std::string t = referenceScene();
    replace(t, "model = \"plug\"", "model = \"" + v.model + "\"");
    setFluidKey(t, "deposit", "\"" + v.deposit + "\"");
    setFluidKey(t, "force_update", "\"" + v.forceUpdate + "\"");
    setFluidKey(t, "overlap", v.overlap ? "true" : "false");
    for (const auto& [key, value] : v.fluidKeys) setFluidKey(t, key, value);
    replace(t, "drag = \"gidaspow\"",
            "drag = \"" + v.drag + "\"" + (v.filterLength > 0.0 ? "\nfilter_length = " + number(v.filterLength) : ""));
    replace(t, "seed = 20261212", "seed = " + std::to_string(v.seed));
    replace(t, "inlet_velocity = 0.132", "inlet_velocity = " + number(v.inletVelocity));
    replace(t, "cell_size = 2.94e-3", "cell_size = " + number(v.cellSize));
    replace(t, "coupling_interval = 50", "coupling_interval = " + std::to_string(v.couplingInterval));
    replace(t, "start_time = 1.0", "start_time = " + number(v.settle));
    replace(t, "ramp_time = 0.8", "ramp_time = " + number(v.ramp));
    replace(t, "density = 2330\n\n[[material]]", "density = " + number(v.particleDensity) + "\n\n[[material]]");
    replace(t, "duration = 1.0", "duration = " + number(v.settle));
    replace(t, "duration = 0.8", "duration = " + number(v.ramp));
    replace(t, "duration = 60.0", "duration = " + number(v.hold));
    const auto out = t.find("[output]"), next = t.find("[[stage]]", out);
    t.erase(out, next - out);
    return t;
}

} // namespace

BedResult runBed(const BedVariant& v)
{
    BedResult r;
    Scene s = loadSceneText(variantScene(v), v.label + ".toml", builtinRegistry());
    prepareScene(s, false);
    World& w = *s.world;
    double weight = 0.0; // buoyant
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
        const double rr = w.particles.radius[i];
        weight += 9.81 * (w.particles.mass[i] - 1000.0 * 4.0 / 3.0 * std::numbers::pi * rr * rr * rr);
    }
    const double area = std::numbers::pi * 0.0127 * 0.0127;
    // The protocol's stages, stopping before the averaging window, then the window by hand.
    const double end = v.settle + v.ramp + v.hold, from = end - v.averageOver;
    std::vector<Stage> before = s.stages;
    before.back().duration = v.hold - v.averageOver;
    const auto t0 = std::chrono::steady_clock::now();
    const RunOutcome o = runStages(w, before, false, {});
    double sumDp = 0.0, sumTop = 0.0, sumTop2 = 0.0, sumBottom = 0.0;
    std::size_t samples = 0;
    bool ok = o.status == RunStatus::Completed;
    if (!ok) r.failure = o.message;
    while (ok && w.time < end - 0.5 * w.settings.dt) {
        if (!w.advance()) {
            ok = false;
            r.failure = *w.failure();
            break;
        }
        if (w.time < from) continue;
        double top = -1e30;
        for (std::size_t i = 0; i < w.particles.size(); ++i)
            top = std::max(top, w.particles.position[i].z + w.particles.radius[i]);
        sumDp += w.probes.at("fluid/pressure_drop");
        sumTop += top;
        sumTop2 += top * top;
        r.minVoidFraction = std::min(r.minVoidFraction, w.probes.at("fluid/min_void_fraction"));
        r.maxClippedCells = std::max(r.maxClippedCells, w.probes.at("fluid/clipped_cells"));
        r.maxOverlapRatio = std::max(r.maxOverlapRatio, w.maxOverlapRatio());
        sumBottom += w.wallLoads()[0].normal.z; // the scene's first wall is the bottom
        const double onParticles = w.probes.at("fluid/drag_on_particles_z");
        r.maxExchangeMismatch =
            std::max(r.maxExchangeMismatch, std::abs(w.probes.at("fluid/drag_from_cells_z") - onParticles) /
                                                std::max(1e-30, std::abs(onParticles)));
        r.maxContinuityResidual = std::max(r.maxContinuityResidual, w.probes.at("fluid/continuity_residual"));
        ++samples;
    }
    r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.simulated = w.time;
    r.completed = ok;
    if (samples > 0) {
        r.pressureRatio = sumDp / double(samples) * area / weight;
        r.height = sumTop / double(samples);
        r.heightSpread = std::sqrt(std::max(0.0, sumTop2 / double(samples) - r.height * r.height));
        r.bottomSupport = std::abs(sumBottom) / double(samples) / weight;
    }
    double solid = 0.0;
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
        const double rr = w.particles.radius[i];
        solid += 4.0 / 3.0 * std::numbers::pi * rr * rr * rr;
        if (w.particles.position[i].z + rr > 0.45 - 2.0 * rr) ++r.aboveOutlet;
    }
    if (r.height > 0.0) r.bedVoidFraction = 1.0 - solid / (area * r.height);
    r.stateHash = w.stateHash();
    return r;
}

std::optional<double> minimumFluidization(const std::vector<double>& U, const std::vector<double>& ratio)
{
    // Ergun's form on the packed branch, ratio = a U + b U^2 (least squares), then a U + b U^2 = 1.
    double s2 = 0, s3 = 0, s4 = 0, r1 = 0, r2 = 0;
    int n = 0;
    for (std::size_t k = 0; k < U.size(); ++k) {
        if (ratio[k] >= 0.8) continue;
        const double u = U[k];
        s2 += u * u, s3 += u * u * u, s4 += u * u * u * u, r1 += u * ratio[k], r2 += u * u * ratio[k];
        ++n;
    }
    if (n < 2) return std::nullopt;
    const double det = s2 * s4 - s3 * s3;
    if (det <= 0.0) return std::nullopt;
    const double a = (r1 * s4 - r2 * s3) / det, b = (s2 * r2 - s3 * r1) / det;
    if (std::abs(b) < 1e-12) return a > 0.0 ? std::optional<double>(1.0 / a) : std::nullopt;
    const double disc = a * a + 4.0 * b;
    if (disc < 0.0) return std::nullopt;
    const double root = (-a + std::sqrt(disc)) / (2.0 * b);
    return root > 0.0 ? std::optional<double>(root) : std::nullopt;
}

} // namespace pellet::fluidcases
