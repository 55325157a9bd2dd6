#pragma once
// Registration functions of the built-in plugins, one per file.

#include "pellet/engine/registry.hpp"

namespace pellet {

void registerGravity(Registry& r);
void registerInsertion(Registry& r);
void registerHdf5Output(Registry& r);
void registerCheckpoint(Registry& r);

/// Throws ParamError(key, ...) unless a file can be created at path.
void checkWritable(const std::filesystem::path& path, const std::string& key);

} // namespace pellet
