#pragma once
// `--set KEY=VALUE` on the parsed scene, before it is checked (LoadOptions::overrides).
#include <toml++/toml.h>

#include <string>

namespace pellet {

/// Applies one override: KEY a dotted path (tables made where missing; an array of tables
/// entered by index from 0 or by a table's `name`), VALUE parsed as TOML (a bare word is a
/// string). Throws SceneError naming the override when the path cannot be followed.
void applyOverride(toml::table& root, const std::string& key, const std::string& value, const std::string& file);

} // namespace pellet
