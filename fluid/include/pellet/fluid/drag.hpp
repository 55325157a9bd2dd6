#pragma once
/// @file drag.hpp
/// Drag laws: pure functions Fhat(eps, Re) evaluated in batches over particle spans and
/// registered by name. Built-in laws live one per file in fluid/src/drag/; a user's law is a
/// shared library with the C interface of drag_abi.h, loaded by loadDragLibrary().

#include "pellet/fluid/drag_abi.h"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace pellet::fluid {

/// A drag law as the coupling sees it: a name, its validity and source, a batch function.
struct DragLaw {
    std::string name;
    std::string doc; ///< formula source and validity range, one line
    pellet_drag_evaluate_fn evaluate = nullptr;
    std::shared_ptr<void> library; ///< keeps a loaded shared library open while the law lives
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
