#pragma once
/// @file drag.hpp
/// Drag laws: pure functions Fhat(eps, Re) evaluated in batches over particle spans and
/// registered by name. Built-in laws live one per file in fluid/src/drag/, each with the
/// constants a scene may set ([fluid] LAW_CONSTANT, e.g. richardson_zaki_exponent); a user's law
/// is a shared library with the C interface of drag_abi.h, loaded by loadDragLibrary().

#include "pellet/fluid/drag_abi.h"

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace pellet::fluid {

/// A dimensionless constant of a drag law that a scene may set, with its published value.
struct DragConstant {
    const char* name;
    const char* doc;
    double fallback, min, max; ///< the law's own value and the allowed range
};

/// A drag law as the coupling sees it: a name, its validity and source, its constants and their
/// values, a batch function.
struct DragLaw {
    std::string name;
    std::string doc; ///< formula source and validity range, one line
    std::vector<DragConstant> constants;
    std::vector<double> values; ///< one per constant, what evaluate() uses (their fallbacks at first)
    std::function<void(const pellet_drag_batch*, const double* values)> evaluateWith;
    std::shared_ptr<void> library; ///< keeps a loaded shared library open while the law lives

    void evaluate(const pellet_drag_batch* batch) const { evaluateWith(batch, values.data()); }
    /// The [fluid] key that sets a constant: "<law>_<constant>".
    std::string key(const DragConstant& c) const { return name + "_" + c.name; }
};

/// The built-in laws, sorted by name.
const std::vector<DragLaw>& builtinDragLaws();
const DragLaw* findDragLaw(const std::string& name);
std::vector<std::string> dragLawNames();

/// Loads a user's law; throws std::runtime_error naming the file and what is wrong (missing
/// file, missing symbol, ABI version mismatch) before anything runs.
DragLaw loadDragLibrary(const std::filesystem::path& file);

/// Convenience for tests and tables: one value.
double evaluateFhat(const DragLaw& law, double eps, double re, double diameter = 1e-3, double fluidDensity = 1000.0,
                    double fluidViscosity = 1e-3);

} // namespace pellet::fluid
