#pragma once
// Registration functions of the built-in plugins, one per file.

#include "pellet/engine/registry.hpp"

namespace pellet {

void registerGravity(Registry& r);
void registerInsertion(Registry& r);
/// The file insertion's plugin (file_insertion.cpp): the CSV file at path, its particles of one
/// material.
std::unique_ptr<Plugin> makeFileInsertion(const std::string& path, std::uint16_t material, double density);
void registerHdf5Output(Registry& r);
void registerCheckpoint(Registry& r);

/// Throws ParamError(key, ...) unless a file can be created at path.
void checkWritable(const std::filesystem::path& path, const std::string& key);

} // namespace pellet
