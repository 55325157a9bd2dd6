// Drag laws against the golden table tests/data/drag_golden.csv (an independent
// re-implementation of each law's primary source), at their switch points (Re = 999 and 1001,
// eps = 0.79 and 0.81), and the user-library loader's errors.
#include "pellet/fluid/drag.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

using namespace pellet::fluid;

namespace {

struct GoldenRow {
    std::string law;
    std::vector<std::pair<double, double>> points; // (eps, Re)
    std::vector<double> fhat;
};

std::vector<GoldenRow> readGolden()
{
    std::ifstream in(std::string(PELLET_SOURCE_DIR) + "/tests/data/drag_golden.csv");
    std::string line;
    std::vector<std::pair<double, double>> points;
    std::vector<GoldenRow> rows;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::stringstream s(line);
        std::string cell;
        std::getline(s, cell, ',');
        if (cell == "law") {
            while (std::getline(s, cell, ',')) {
                const auto colon = cell.find(':');
                points.push_back({std::stod(cell.substr(0, colon)), std::stod(cell.substr(colon + 1))});
            }
            continue;
        }
        GoldenRow row{cell, points, {}};
        while (std::getline(s, cell, ',')) row.fhat.push_back(std::stod(cell));
        rows.push_back(row);
    }
    return rows;
}

} // namespace

TEST(DragLaws, EveryBuiltinLawMatchesTheGoldenTable)
{
    const auto rows = readGolden();
    ASSERT_EQ(rows.size(), builtinDragLaws().size()) << "one golden row per built-in law";
    for (const auto& row : rows) {
        const DragLaw* law = findDragLaw(row.law);
        ASSERT_NE(law, nullptr) << row.law;
        for (std::size_t k = 0; k < row.points.size(); ++k) {
            const auto [eps, re] = row.points[k];
            // Five decimals printed: half a unit in the last place.
            EXPECT_NEAR(evaluateFhat(*law, eps, re), row.fhat[k], 5.1e-6)
                << row.law << " at eps = " << eps << ", Re = " << re;
        }
    }
}

TEST(DragLaws, AConstantSetByTheSceneChangesTheLawAsItsFormulaSays)
{
    // Each law's constants start at its published values (the golden table checks those); the
    // values here are checked against the formula's own structure, at eps = 1 where the
    // constant drops out.
    DragLaw rz = *findDragLaw("richardson_zaki");
    ASSERT_EQ(rz.values, std::vector<double>{2.39});
    rz.values = {3.0}; // Fhat = eps^(1 - n) g(Re eps^-n)
    EXPECT_NEAR(evaluateFhat(rz, 0.6, 50), std::pow(0.6, -2.0) * evaluateFhat(rz, 1.0, 50 * std::pow(0.6, -3.0)),
                1e-12 * evaluateFhat(rz, 0.6, 50));
    DragLaw wy = *findDragLaw("wen_yu");
    wy.values = {2.0};
    EXPECT_NEAR(evaluateFhat(wy, 0.7, 10), evaluateFhat(wy, 1.0, 10) / 0.49, 1e-12);
    DragLaw df = *findDragLaw("di_felice");
    df.values = {3.2, 0.0}; // no dip: chi = chi_max at every Re
    for (const double re : {1.0, 31.6, 1000.0})
        EXPECT_NEAR(evaluateFhat(df, 0.5, re) / evaluateFhat(df, 1.0, re), std::pow(0.5, -3.2), 1e-12) << re;
    DragLaw g = *findDragLaw("gidaspow");
    g.values = {0.6};
    EXPECT_DOUBLE_EQ(evaluateFhat(g, 0.7, 50), evaluateFhat(*findDragLaw("wen_yu"), 0.7, 50));
    EXPECT_DOUBLE_EQ(evaluateFhat(g, 0.55, 50), evaluateFhat(*findDragLaw("ergun"), 0.55, 50));
}

TEST(DragLaws, SelectedGridValuesOfTheReference)
{
    // values of the reference table's full grids (four significant digits; drag_golden.py
    // reproduces them).
    struct Case {
        const char* law;
        double eps, re, fhat;
    };
    for (const Case& c : {Case{"beetstra", 0.40, 0.1, 37.85}, Case{"beetstra", 0.95, 1000, 38.70},
                          Case{"di_felice", 0.60, 100, 25.35}, Case{"koch_hill", 0.80, 1000, 76.37},
                          Case{"gidaspow", 0.95, 0.1, 1.243}, Case{"gidaspow", 0.60, 1000, 279.3}})
        EXPECT_NEAR(evaluateFhat(*findDragLaw(c.law), c.eps, c.re), c.fhat, 5e-4 * c.fhat) << c.law;
}

TEST(DragLaws, SwitchPointsAreTakenOnTheDocumentedSide)
{
    const DragLaw& g = *findDragLaw("gidaspow");
    const DragLaw& ergun = *findDragLaw("ergun");
    const DragLaw& wenYu = *findDragLaw("wen_yu");
    EXPECT_DOUBLE_EQ(evaluateFhat(g, 0.79, 50), evaluateFhat(ergun, 0.79, 50));
    EXPECT_DOUBLE_EQ(evaluateFhat(g, 0.81, 50), evaluateFhat(wenYu, 0.81, 50));
    EXPECT_DOUBLE_EQ(evaluateFhat(g, 0.8, 50), evaluateFhat(wenYu, 0.8, 50)); // Wen-Yu from 0.8 on
    // C_D = 0.44 from Re = 1000 on (Wen-Yu): 0.44 Re/24 eps^-3.65 at 1001, formula at 999.
    EXPECT_NEAR(evaluateFhat(wenYu, 0.9, 1001), 0.44 * 1001 / 24 * std::pow(0.9, -3.65), 1e-12);
    EXPECT_NEAR(evaluateFhat(wenYu, 0.9, 999), (1 + 0.15 * std::pow(999.0, 0.687)) * std::pow(0.9, -3.65), 1e-12);
}

TEST(DragLaws, IsolatedStokesSphereHasFhatOne)
{
    // Fhat -> 1 for an isolated sphere in Stokes flow (the normalisation's definition). At
    // Re = 1e-6 the inertial terms are below 1 % (Schiller-Naumann: 0.15 Re^0.687 = 1.2e-5).
    for (const char* name : {"schiller_naumann", "wen_yu", "koch_hill", "beetstra", "tenneti"})
        EXPECT_NEAR(evaluateFhat(*findDragLaw(name), 1.0 - 1e-9, 1e-6), 1.0, 0.01) << name;
    // Dallavalle's C_D = (0.63 + 4.8/sqrt(Re))^2 tends to 4.8^2 24/Re: Di Felice's Fhat to
    // 4.8^2/24 = 0.96, plus 2 x 0.63 x 4.8 sqrt(Re)/24 = 2.5e-4 at Re = 1e-6.
    EXPECT_NEAR(evaluateFhat(*findDragLaw("di_felice"), 1.0 - 1e-9, 1e-6), 0.96, 1e-3);
}

TEST(DragLibrary, MissingFileIsAClearError)
{
    try {
        loadDragLibrary("no/such/libdrag.so");
        FAIL() << "expected an error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
    }
}

void expectLoadError(const char* library, const std::string& expected)
{
    try {
        loadDragLibrary(library);
        FAIL() << "expected an error from " << library;
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
}

TEST(DragLibrary, ALibraryWithoutTheSymbolsIsRejected)
{
    expectLoadError(PELLET_BAD_DRAG_NOSYMBOL, "missing symbol 'pellet_drag_evaluate'");
}

TEST(DragLibrary, AnotherAbiVersionIsRejected)
{
    expectLoadError(PELLET_BAD_DRAG_VERSION, "built for drag ABI version 999, this pellet loads versions 1 to 2");
}

TEST(DragLibrary, AVersionOneLibraryStillLoadsWithoutConstants)
{
    // Version 2 only appended to the batch: a version-1 law reads what it always read.
    const DragLaw law = loadDragLibrary(PELLET_VERSION1_DRAG);
    EXPECT_EQ(law.name, "version_one");
    EXPECT_TRUE(law.constants.empty());
    EXPECT_DOUBLE_EQ(evaluateFhat(law, 0.4, 10.0), 2.5); // its Fhat = 1 / eps
}

TEST(DragLaws, RichardsonZakiHoldsAHomogeneousBedWhereTheSlipIsTheTerminalVelocityTimesEpsToTheN)
{
    // Model A: a bed at rest at void fraction eps carries its buoyant weight W' when the drag is
    // eps W' (the rest is the pressure gradient's share), i.e. Fhat 3 pi mu d U = eps W'. The law
    // is built so that this happens at U = U_t eps^2.39 (Richardson & Zaki 1954), with U_t the
    // terminal velocity of the isolated sphere on Brown & Lawler's curve.
    const DragLaw& law = *findDragLaw("richardson_zaki");
    const double d = 5.88e-3, rhoF = 1000, mu = 1e-3, g = 9.81, rhoP = 2330;
    const double weight = (rhoP - rhoF) * g * std::numbers::pi / 6 * d * d * d;
    auto bisect = [](auto f, double lo, double hi) {
        for (int k = 0; k < 200; ++k) {
            const double m = 0.5 * (lo + hi);
            (f(m) < 0 ? lo : hi) = m;
        }
        return 0.5 * (lo + hi);
    };
    // Terminal velocity: the isolated sphere (eps -> 1) carries W'.
    auto fluidForce = [&](double eps, double u) {
        return evaluateFhat(law, eps, rhoF * d * u / mu) * 3 * std::numbers::pi * mu * d * u;
    };
    const double ut = bisect([&](double u) { return fluidForce(1.0, u) - weight; }, 1e-3, 5.0);
    EXPECT_NEAR(rhoF * d * ut / mu, 3003, 5); // Re_t about 3000 for the study's spheres
    for (double u : {0.05, 0.132, 0.3}) {
        const double eps = bisect([&](double e) { return e * weight - fluidForce(e, u); }, 0.3, 1.0);
        EXPECT_NEAR(eps, std::pow(u / ut, 1 / 2.39), 1e-9) << "U = " << u;
    }
}

TEST(DragLaws, BrownLawlerIsolatedSphereMatchesItsPublishedCurve)
{
    // C_D of the correlation (Brown & Lawler 2003, eq. 19) at Re = 3000 and 1e4: 0.3922, 0.4106;
    // Stokes at small Re (Fhat -> 1).
    const DragLaw& law = *findDragLaw("richardson_zaki");
    for (auto [re, cd] : {std::pair{3000.0, 0.3922}, std::pair{1e4, 0.4106}})
        EXPECT_NEAR(evaluateFhat(law, 1.0, re) * 24 / re, cd, 2e-4) << re;
    EXPECT_NEAR(evaluateFhat(law, 1.0, 1e-6), 1.0, 1e-3);
}

TEST(DragLaws, CfdemsGidaspowDiffersFromGidaspowOnlyAboveRe1000OnTheWenYuBranch)
{
    // CFDEM's GidaspowDrag has no C_D = 0.44 plateau: the same law below Re = 1000 and on the
    // Ergun branch, (1 + 0.15 Re^0.687) eps^-3.65 above, which falls below the plateau (at
    // Re = 3000: 0.686 of it, C_D = 0.30 instead of 0.44).
    const DragLaw& g = *findDragLaw("gidaspow");
    const DragLaw& c = *findDragLaw("gidaspow_cfdem");
    for (double eps : {0.5, 0.79, 0.85, 0.95})
        for (double re : {0.1, 10.0, 500.0, 999.0})
            EXPECT_DOUBLE_EQ(evaluateFhat(c, eps, re), evaluateFhat(g, eps, re)) << eps << " " << re;
    EXPECT_DOUBLE_EQ(evaluateFhat(c, 0.6, 3000), evaluateFhat(g, 0.6, 3000)); // Ergun: no cap either way
    EXPECT_NEAR(evaluateFhat(c, 0.9, 3000), (1 + 0.15 * std::pow(3000.0, 0.687)) * std::pow(0.9, -3.65), 1e-12);
    EXPECT_NEAR(evaluateFhat(c, 0.9, 3000) / evaluateFhat(g, 0.9, 3000), 0.686, 1e-3);
}
