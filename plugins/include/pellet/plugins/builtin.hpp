#pragma once
/// @file builtin.hpp
/// Registers pellet's own plugins: gravity, random and file insertion, HDF5 output,
/// checkpoints.

#include "pellet/engine/registry.hpp"

namespace pellet {

void registerBuiltinPlugins(Registry& r);

/// The version string stamped into every output.
const char* pelletVersion();

} // namespace pellet
