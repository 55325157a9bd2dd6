// The [fluid] table: every key of the coupling and of its models, read into their settings,
// and the three fluid plugins registered (docs/toml-reference.md lists the keys).
#include "coupling.hpp"
#include "pellet/engine/world.hpp"
#include "pellet/fluid/register.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace pellet::fluid {

namespace {

ParamSpec optional(ParamSpec p)
{
    p.optional = true;
    return p;
}

ParamSpec forcesParam()
{
    ParamSpec p;
    p.key = "forces";
    p.type = ParamType::StringList;
    p.doc = "fluid forces on the particles, any of: drag, pressure_gradient, viscous_stress, added_mass";
    p.fallback = ParamValue(std::vector<std::string>{"drag", "pressure_gradient", "viscous_stress", "added_mass"});
    return p;
}

/// Each built-in law's constants as [fluid] keys, "<law>_<constant>" (dimensionless).
std::vector<ParamSpec> dragConstantParams()
{
    std::vector<ParamSpec> out;
    for (const DragLaw& law : builtinDragLaws())
        for (const DragConstant& c : law.constants)
            out.push_back(
                realParam(law.key(c), "-", "drag = \"" + law.name + "\": " + c.doc, c.fallback, c.min, c.max));
    return out;
}

/// "name = value (range [min, max]: doc)" for each of a law's constants, one per line.
std::string describeConstants(const DragLaw& law)
{
    std::ostringstream s;
    for (const DragConstant& c : law.constants)
        s << "\n  " << c.name << " = " << c.fallback << " (range [" << c.min << ", " << c.max << "]: " << c.doc << ")";
    return s.str();
}

/// A user's law from its library, with the scene's values of the constants it declares (in its
/// order; its own values where the scene gives none).
DragLaw libraryDragLaw(const Params& p, const BuildContext& ctx)
{
    std::filesystem::path lib = p.string("drag_library");
    if (lib.is_relative()) lib = ctx.sceneDir / lib;
    DragLaw law;
    try {
        law = loadDragLibrary(lib);
    } catch (const std::runtime_error& e) {
        throw ParamError("drag_library", e.what());
    }
    if (!p.given("drag_library_constants")) return law;
    const auto values = p.get<std::vector<double>>("drag_library_constants");
    if (values.size() != law.constants.size())
        throw ParamError(
            "drag_library_constants",
            std::to_string(values.size()) + " values for the " + std::to_string(law.constants.size()) +
                " constants the law '" + law.name + "' declares" +
                (law.constants.empty() ? std::string(" (none)") : ", in this order:" + describeConstants(law)));
    for (std::size_t k = 0; k < values.size(); ++k) {
        const DragConstant& c = law.constants[k];
        if (!(values[k] >= c.min && values[k] <= c.max)) {
            std::ostringstream why;
            why << "value " << k + 1 << " (" << c.name << ") is " << values[k] << ", outside the law's range [" << c.min
                << ", " << c.max << "]";
            throw ParamError("drag_library_constants", why.str());
        }
        law.values[k] = values[k];
    }
    return law;
}

/// The scene's law with the values of its constants; a constant of another law is an error.
DragLaw chosenDragLaw(const Params& p, const BuildContext& ctx)
{
    const bool library = !p.string("drag_library").empty();
    const std::string chosen = library ? "drag_library" : p.string("drag");
    for (const DragLaw& other : builtinDragLaws())
        for (const DragConstant& c : other.constants)
            if (p.given(other.key(c)) && (library || other.name != chosen))
                throw ParamError(other.key(c), "sets a constant of drag = \"" + other.name +
                                                   "\", but this scene's law is " +
                                                   (library ? "a drag_library's" : "\"" + chosen + "\""));
    if (library) return libraryDragLaw(p, ctx);
    if (p.given("drag_library_constants"))
        throw ParamError("drag_library_constants",
                         "sets a drag_library's constants, but this scene has no drag_library");
    DragLaw law = *findDragLaw(chosen);
    for (std::size_t k = 0; k < law.constants.size(); ++k) law.values[k] = p.real(law.key(law.constants[k]));
    return law;
}

namespace {

/// The fluid and its inflow.
std::vector<ParamSpec> fluidParams()
{
    return {
        realParam("density", "kg/m^3", "fluid density", 1000.0, 0.0, 1e5, true),
        realParam("viscosity", "Pa s", "fluid dynamic viscosity", 1e-3, 0.0, 1e3, true),
        optional(vectorParam("gravity", "m/s^2",
                             "gravity as the fluid feels it; default the scene's [gravity] acceleration (none "
                             "without [gravity]); a value that differs from it is warned about",
                             std::nullopt)),
        realParam("inlet_velocity", "m/s", "superficial velocity U at the inlet (bottom) after the ramp", 0.0, 0.0,
                  100.0),
        realParam("start_time", "s", "the inflow is zero until this time", 0.0, 0.0),
        realParam("ramp_time", "s", "then rises linearly to inlet_velocity over this time", 0.8, 0.0),
    };
}

/// The region and its cells.
std::vector<ParamSpec> regionParams()
{
    return {
        stringParam("region", "shape of the fluid region, axis along z", "cylinder", {"cylinder", "box"}),
        vectorParam("center", "m", "cylinder: a point on the axis (its z is ignored)", Vec3{}),
        optional(realParam("radius", "m", "cylinder: radius of the fluid region (the pipe's inner radius)",
                           std::nullopt, 0.0, 1e3, true)),
        optional(vectorParam("box_min", "m", "box: low corner (x, y, z)", std::nullopt)),
        optional(vectorParam("box_max", "m", "box: high corner (x, y, z)", std::nullopt)),
        optional(realParam("bottom", "m", "cylinder: z of the inlet", std::nullopt)),
        optional(realParam("top", "m", "cylinder: z of the outlet", std::nullopt)),
        realParam("cell_size", "m", "edge of the cubic cells (typically d/3 to d/2)", std::nullopt, 0.0, 1e3, true),
    };
}

/// How the particles' volume becomes a void fraction.
std::vector<ParamSpec> voidFractionParams()
{
    return {
        stringParam("void_fraction", "void-fraction scheme (docs/fluid.md)", "diffusion", voidSchemeNames()),
        stringParam("deposit",
                    "diffusion: how each sphere is put on the cells before the filter: \"exact\" "
                    "overlaps or \"divided\" into 29 sub-volumes (faster; docs/fluid.md gives the cost in accuracy)",
                    "exact", {"exact", "divided"}),
        optional(realParam("filter_length", "m",
                           "diffusion: filter bandwidth b (D T = b^2/4); default one (largest) particle diameter",
                           std::nullopt, 0.0, 1e3)),
        intParam("filter_steps", "diffusion: backward-Euler steps of the filter", 2, 1, 100),
        realParam("filter_tolerance", "-",
                  "diffusion: residual of each iterative filter solve relative to its largest right-hand side; "
                  "the void fraction's error is below about a quarter of it (the total stays exact); sections "
                  "of at most 256 cells per layer are solved directly, without it",
                  1e-4, 1e-12, 1e-2),
        realParam("big_particle_factor", "-", "big_particle: radius of the spreading sphere over the particle's", 2.0,
                  1.0, 10.0),
        realParam("cfdem_porosity", "-",
                  "cfdem_big_particle and cfdem_divided: CFDEM's porosity; the cells whose centres lie within "
                  "r porosity^(1/3) share the particle's volume equally (big particle), the markers lie on a sphere "
                  "of r porosity^(1/3) (divided)",
                  1.0, 1.0, 27.0),
        realParam("min_void_fraction", "-",
                  "void fractions below this are clipped, with a warning; the volume taken out is the probe "
                  "fluid/dropped_volume (CFDEM's alphaMin)",
                  0.1, 0.0, 0.9, true),
    };
}

/// The drag and how the two phases exchange it.
std::vector<ParamSpec> exchangeParams()
{
    return {
        stringParam("drag", "built-in drag law", "gidaspow", dragLawNames()),
        stringParam("drag_library", "a shared library with a user's drag law (overrides drag; docs/fluid.md)", ""),
        optional(realListParam("drag_library_constants", "-",
                               "the values of the constants the drag_library declares, in its order (drag ABI "
                               "version 2; default the library's own values; docs/fluid.md)",
                               std::nullopt)),
        intParam("coupling_interval", "DEM steps per fluid step", 50, 1, 100000),
        stringParam("model_type",
                    "\"A\": the fluid feels -eps grad p, the particles -V_p grad p; \"B\": the fluid -grad p, the "
                    "particles the Archimedes force and the drag over eps; \"Bfull\": the fluid as in B, the "
                    "particles the drag over eps and -V_p grad p (CFDEM's model types; B and Bfull in the plug and "
                    "volume_averaged models; docs/fluid.md, \"Model A and model B\")",
                    "A", {"A", "B", "Bfull"}),
        stringParam("sampling",
                    "how the particles sample the cells: \"trilinear\" interpolation, or \"centre_cell\", the cell "
                    "holding the centre (CFDEM without its interpolation switch)",
                    "trilinear", {"trilinear", "centre_cell"}),
        stringParam("exchange",
                    "what the fluid takes: \"particle_drag\", the drag the particles received (conservative), or "
                    "\"implicit_slip\", -K_c (u - Us_c) all implicit from the cells' drag coefficients and "
                    "K-weighted particle velocities (CFDEM's Ksl; volume_averaged with implicit_drag = true)",
                    "particle_drag", {"particle_drag", "implicit_slip"}),
        stringParam("force_update",
                    "\"every_step\": the particles sample the fields each DEM step (eps interpolated in time); "
                    "\"fluid_step\": at fluid steps only, the forces then held (drag still implicit in v; faster, "
                    "docs/fluid.md gives the cost in accuracy)",
                    "every_step", {"every_step", "fluid_step"}),
        boolParam("overlap",
                  "solve each fluid step on a second thread while the DEM advances the next interval; the "
                  "particles then see fields one coupling interval older (the same results on one core; "
                  "docs/fluid.md gives the cost in accuracy)",
                  false),
        forcesParam(),
        realParam("drag_fluctuation", "-",
                  "sigma: the neighbour-induced drag fluctuation's standard deviation per component over the mean "
                  "drag (an Ornstein-Uhlenbeck force per particle; 0: off; docs/fluid.md, \"Drag fluctuations\")",
                  0.0, 0.0, 2.0),
        realParam("drag_fluctuation_time", "-",
                  "c: the fluctuation's correlation time c d / |u - v| over the time the fluid takes to pass a "
                  "diameter",
                  1.0, 0.01, 100.0, true),
        realParam("added_mass_coefficient", "-", "C_a of the added mass C_a rho_f V_p", 0.5, 0.0, 10.0),
    };
}

} // namespace

std::vector<ParamSpec> couplingParams()
{
    std::vector<ParamSpec> specs;
    for (auto group : {fluidParams, regionParams, voidFractionParams, exchangeParams, dragConstantParams})
        for (ParamSpec& c : group()) specs.push_back(std::move(c));
    return specs;
}

std::vector<ParamSpec> volumeAveragedParams()
{
    return {
        realParam("relative_tolerance", "-", "ARKStep relative tolerance of the momentum predictor", 1e-4, 0.0, 0.1,
                  true),
        realParam("absolute_tolerance", "m/s", "ARKStep absolute tolerance of eps u", 1e-6, 0.0, 1.0, true),
        realParam("pressure_tolerance", "-", "PCG residual of the pressure equation relative to its right-hand side",
                  1e-9, 0.0, 1e-2, true),
        stringParam("pressure_preconditioner",
                    "PCG's preconditioner of the pressure equation: \"two_level\" (Jacobi and the layer-averaged "
                    "problem) or \"multigrid\" (an aggregation V-cycle; docs/fluid.md, \"volume_averaged\")",
                    "two_level", {"two_level", "multigrid"}),
        boolParam("void_fraction_rate", "keep d eps/dt in the continuity equation (false: div(eps u) = 0)", true),
        stringParam("predictor",
                    "the momentum predictor: \"imex_rk\" (ARKStep, advection explicit, steps by error control "
                    "or predictor_steps) or \"implicit_euler\" (one backward-Euler step per fluid step, "
                    "advection with the last fluxes implicit: stable at any Courant number, first order; "
                    "relative_tolerance sets its BiCGStab solve; docs/fluid.md, \"volume_averaged\")",
                    "imex_rk", {"imex_rk", "implicit_euler"}),
        intParam("order", "order of the ARK IMEX method of the predictor (3: 24 evaluations per step, 4: 36)", 3, 2, 5),
        intParam("predictor_steps",
                 "0: the predictor's steps chosen by its error control (the tolerances above); n: n equal steps "
                 "per fluid step, no error control (faster; docs/fluid.md gives the cost in accuracy)",
                 0, 0, 1000),
        realParam("grad_div", "m^2/s",
                  "grad-div stabilisation gamma grad(div(eps u) + d eps/dt) in the predictor (implicit); 0: off; "
                  "docs/fluid.md, \"volume_averaged\"",
                  0.0, 0.0, 1e3),
        boolParam("implicit_drag",
                  "take the drag's dependence on the fluid velocity implicitly in the predictor (stiff drag; the "
                  "exchange is then exact only at the fluid step's start, docs/fluid.md)",
                  false),
        stringParam("turbulence", "\"laminar\" or the \"k_epsilon\" eddy viscosity (docs/fluid.md, \"Turbulence\")",
                    "laminar", {"laminar", "k_epsilon"}),
        realParam("turbulence_intensity", "-", "k_epsilon: inflow intensity I, k_in = 1.5 (I U)^2", 0.05, 0.0, 1.0),
        optional(realParam("turbulence_length", "m",
                           "k_epsilon: inflow length scale l, e_in = C_mu^(3/4) k_in^(3/2) / l; default 0.07 D_h",
                           std::nullopt, 0.0, 1e3, true)),
        optional(realParam("initial_k", "m^2/s^2", "k_epsilon: initial k everywhere; default the inflow's",
                           std::nullopt, 0.0, 1e6)),
        optional(realParam("initial_epsilon", "m^2/s^3",
                           "k_epsilon: initial dissipation rate everywhere; default the inflow's", std::nullopt, 0.0,
                           1e9, true))};
}

std::vector<ParamSpec> axialParams()
{
    return {realParam("sound_speed", "m/s", "artificial sound speed c; the continuity error scales as (U/c)^2", 10.0,
                      0.0, 1e4, true),
            optional(realParam("grad_div", "m^2/s",
                               "grad-div damping of the acoustic modes; default 2 c L / pi (critical for the slowest)",
                               std::nullopt, 0.0, 1e6)),
            realParam("relative_tolerance", "-", "ARKStep relative tolerance", 1e-4, 0.0, 0.1, true),
            realParam("absolute_tolerance", "-", "ARKStep absolute tolerance (Pa and m/s)", 1e-6, 0.0, 1.0, true),
            boolParam("void_fraction_rate", "keep d eps/dt in the continuity equation", true),
            stringParam("wall_friction", "pipe: laminar 8 mu u/D_h below Re_D 2300, Blasius above; none", "pipe",
                        {"pipe", "none"})};
}

/// The fluid region and the cell size, checked against each other.
void readRegion(const Params& p, CouplingSettings& s)
{
    if (p.string("region") == "cylinder") {
        s.region.shape = Region::Shape::Cylinder;
        for (const char* key : {"radius", "bottom", "top"})
            if (!p.given(key)) throw ParamError(key, std::string("a cylinder region needs '") + key + "'");
        s.region.centerX = p.vector("center").x, s.region.centerY = p.vector("center").y;
        s.region.radius = p.real("radius");
        s.region.zMin = p.real("bottom"), s.region.zMax = p.real("top");
        if (!(s.region.zMax > s.region.zMin)) throw ParamError("top", "top must be above bottom");
    } else {
        for (const char* key : {"box_min", "box_max"})
            if (!p.given(key)) throw ParamError(key, std::string("a box region needs '") + key + "'");
        s.region.shape = Region::Shape::Box;
        s.region.boxMin = p.vector("box_min"), s.region.boxMax = p.vector("box_max");
        s.region.zMin = s.region.boxMin.z, s.region.zMax = s.region.boxMax.z;
        for (int d = 0; d < 3; ++d)
            if (!(s.region.boxMax[d] > s.region.boxMin[d])) throw ParamError("box_max", "box_max must exceed box_min");
    }
    s.cellSize = p.real("cell_size");
    const double span = s.region.shape == Region::Shape::Cylinder
                            ? 2.0 * s.region.radius
                            : std::min(s.region.boxMax.x - s.region.boxMin.x, s.region.boxMax.y - s.region.boxMin.y);
    if (s.cellSize > span) throw ParamError("cell_size", "cells larger than the region's width");
    const double cells = (s.region.zMax - s.region.zMin) / s.cellSize * std::pow(span / s.cellSize, 2);
    if (cells > 5e7) {
        // As a double: a cell far smaller than the region gives a count no integer holds.
        char count[32];
        std::snprintf(count, sizeof count, "%.3g", cells);
        throw ParamError("cell_size", std::string("would give about ") + count + " cells (limit 5e7)");
    }
}

/// Which fluid forces the particles feel.
ForceSwitches readForces(const Params& p)
{
    ForceSwitches forces{false, false, false, false};
    for (const auto& f : p.get<std::vector<std::string>>("forces")) {
        if (f == "drag")
            forces.drag = true;
        else if (f == "pressure_gradient")
            forces.pressureGradient = true;
        else if (f == "viscous_stress")
            forces.viscousStress = true;
        else if (f == "added_mass")
            forces.addedMass = true;
        else
            throw ParamError("forces",
                             "unknown force '" + f + "'; allowed: drag, pressure_gradient, viscous_stress, added_mass");
    }
    return forces;
}

/// The fluid's properties and inflow; gravity from [gravity] unless given (and warned about
/// when it differs).
FluidProperties readFluid(const Params& p, const BuildContext& ctx)
{
    FluidProperties fluid;
    fluid.density = p.real("density"), fluid.viscosity = p.real("viscosity");
    fluid.gravity = p.given("gravity") ? p.vector("gravity") : ctx.gravity.value_or(Vec3{});
    if (p.given("gravity") && ctx.gravity && norm(*ctx.gravity - fluid.gravity) > 1e-12 * norm(fluid.gravity))
        std::cerr << "warning: [fluid] gravity (" << fluid.gravity.x << ", " << fluid.gravity.y << ", "
                  << fluid.gravity.z << ") m/s^2 differs from [gravity] acceleration (" << ctx.gravity->x << ", "
                  << ctx.gravity->y << ", " << ctx.gravity->z
                  << ") m/s^2: the fluid and the particles feel different gravities; leave [fluid] gravity out to "
                     "take [gravity]'s\n";
    fluid.inletVelocity = p.real("inlet_velocity"), fluid.startTime = p.real("start_time"),
    fluid.rampTime = p.real("ramp_time");
    if (p.string("model_type") != "A") fluid.formulation = FluidProperties::Formulation::B;
    return fluid;
}

std::unique_ptr<Plugin> makeCoupling(const Params& p, const BuildContext& ctx, std::unique_ptr<FluidModel> model)
{
    CouplingSettings s;
    readRegion(p, s);
    s.voids.scheme = parseVoidScheme(p.string("void_fraction"));
    s.voids.exactDeposit = p.string("deposit") == "exact";
    s.filterLengthGiven = p.given("filter_length");
    if (s.filterLengthGiven) s.voids.filterLength = p.real("filter_length");
    s.voids.filterSteps = int(p.integer("filter_steps"));
    s.voids.filterTolerance = p.real("filter_tolerance");
    s.voids.bigParticleFactor = p.real("big_particle_factor");
    s.voids.cfdemPorosity = p.real("cfdem_porosity");
    s.voids.minVoidFraction = p.real("min_void_fraction");
    s.interval = int(p.integer("coupling_interval"));
    s.holdBetweenFluidSteps = p.string("force_update") == "fluid_step";
    s.centreCellSampling = p.string("sampling") == "centre_cell";
    s.implicitSlipExchange = p.string("exchange") == "implicit_slip";
    s.overlap = p.flag("overlap");
    s.addedMassCoefficient = p.real("added_mass_coefficient");
    s.fluctuation.relativeStd = p.real("drag_fluctuation");
    s.fluctuation.timeScale = p.real("drag_fluctuation_time");
    s.fluctuation.seed = ctx.seed ^ 0x6472616766ULL; // its own stream beside the insertions'
    s.forces = readForces(p);
    s.bfull = p.string("model_type") == "Bfull";
    const FluidProperties fluid = readFluid(p, ctx);
    DragLaw law = chosenDragLaw(p, ctx);
    return makeFluidCoupling(std::move(s), fluid, std::move(law), std::move(model));
}
} // namespace

void warnIfRegionMissesThePipe(const Region& region, const World& w)
{
    if (region.shape != Region::Shape::Cylinder) return;
    for (const auto& wall : w.walls) {
        const auto* pipe = dynamic_cast<const CylinderWall*>(wall.get());
        if (!pipe || std::abs(pipe->axis().z) < 0.999) continue;
        // The wall's axis at the region's mid-height.
        const double s = (0.5 * (region.zMin + region.zMax) - pipe->axisPoint().z) / pipe->axis().z;
        const Vec3 axis = pipe->axisPoint() + s * pipe->axis();
        const double offset = std::hypot(region.centerX - axis.x, region.centerY - axis.y);
        const double R = pipe->radius();
        if (offset + region.radius <= 1.01 * R && region.radius >= 0.9 * R && offset <= 0.05 * R) return;
        std::cerr << "warning: [fluid] the region (radius " << region.radius << " m, axis at x = " << region.centerX
                  << ", y = " << region.centerY << " m) does not fill the pipe wall " << pipe->describe()
                  << ": its axis is " << offset << " m off the wall's and its radius " << region.radius / R
                  << " of the wall's; check [fluid] center and radius (a radius, not a "
                  << "diameter)\n";
        return;
    }
}

void registerFluidPlugins(Registry& r)
{
    auto& table = r.plugins[PluginKind::Fluid];
    auto volumeAveraged = couplingParams();
    for (auto& extra : volumeAveragedParams()) volumeAveraged.push_back(extra);
    table.add({"volume_averaged",
               "3D volume-averaged equations (model A or B): ARKStep IMEX or implicit-Euler momentum predictor, "
               "variable-coefficient pressure equation by PCG",
               volumeAveraged, [](const Params& p, const BuildContext& ctx) {
                   VolumeAveragedSettings s;
                   s.relativeTolerance = p.real("relative_tolerance");
                   s.absoluteTolerance = p.real("absolute_tolerance");
                   s.pressureTolerance = p.real("pressure_tolerance");
                   s.multigridPressure = p.string("pressure_preconditioner") == "multigrid";
                   s.voidFractionRate = p.flag("void_fraction_rate");
                   if (p.string("predictor") == "implicit_euler") {
                       s.predictor = VolumeAveragedSettings::Predictor::ImplicitEuler;
                       for (const char* key : {"grad_div", "predictor_steps", "order"})
                           if (p.given(key))
                               throw ParamError(key, std::string("'") + key +
                                                         "' belongs to predictor = \"imex_rk\"; the implicit_euler "
                                                         "predictor takes one step and has no grad-div term");
                   }
                   s.order = int(p.integer("order"));
                   s.predictorSteps = int(p.integer("predictor_steps"));
                   s.gradDiv = p.real("grad_div");
                   s.implicitDrag = p.flag("implicit_drag");
                   s.kEpsilon = p.string("turbulence") == "k_epsilon";
                   s.inletIntensity = p.real("turbulence_intensity");
                   if (p.given("turbulence_length")) s.inletLength = p.real("turbulence_length");
                   if (p.given("initial_k")) s.initialK = p.real("initial_k");
                   if (p.given("initial_epsilon")) s.initialEpsilon = p.real("initial_epsilon");
                   return makeCoupling(p, ctx, makeVolumeAveragedModel(s));
               }});
    auto axial = couplingParams();
    for (auto& extra : axialParams()) axial.push_back(extra);
    table.add({"axial",
               "area-averaged 1D continuity and momentum (artificial compressibility), ARKStep IMEX; wall friction",
               axial, [](const Params& p, const BuildContext& ctx) {
                   AxialSettings s;
                   s.soundSpeed = p.real("sound_speed");
                   if (p.given("grad_div")) s.gradDiv = p.real("grad_div");
                   s.relativeTolerance = p.real("relative_tolerance");
                   s.absoluteTolerance = p.real("absolute_tolerance");
                   s.voidFractionRate = p.flag("void_fraction_rate");
                   s.wallFriction = p.string("wall_friction") == "none" ? AxialSettings::WallFriction::None
                                                                        : AxialSettings::WallFriction::Pipe;
                   return makeCoupling(p, ctx, makeAxialModel(s));
               }});
    table.add({"plug",
               "prescribed plug flow: U(t)/eps along the axis, pressure gradient from each layer's momentum balance",
               couplingParams(),
               [](const Params& p, const BuildContext& ctx) { return makeCoupling(p, ctx, makePlugModel()); }});
}

} // namespace pellet::fluid
