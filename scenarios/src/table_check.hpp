#pragma once
/// @file table_check.hpp
/// Checking a TOML table against its declaration (ParamSpec): unknown keys (with the closest
/// known one), types, finite numbers, ranges and required keys, each failure a SceneError with
/// the file, line, column, table and key. The scene loader and the sweep file use it.

#include "scene.hpp"

#include <toml++/toml.h>

#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace pellet {

/// Where a table is, for messages: its file, its header as written and its place.
struct Where {
    std::string file;
    std::string table;
    toml::source_region region;
};

/// Throws SceneError "file:line:column: table: key 'key': why" (a value given with --set
/// is named as such).
[[noreturn]] void fail(const Where& w, const toml::source_region& at, const std::string& key, const std::string& why);

/// The declaration s of a key that may be absent although it has no default.
inline ParamSpec optionalParam(ParamSpec s)
{
    s.optional = true;
    return s;
}

/// The shortest text that reads back as v (0.5000001 stays 0.5000001).
std::string exactText(double v);

/// The whole file as text; SceneError "PATH: cannot open the WHAT file" when it cannot be read.
std::string readTextFile(const std::filesystem::path& path, const std::string& what);

/// TOML text parsed; a syntax error is a SceneError "file:line:column: syntax error: ...".
toml::table parseToml(const std::string& text, const std::string& file);

/// Checks every key of t against specs; keys in `alsoAllowed` are handled by the caller.
Params checkTable(const toml::table& t, const std::vector<ParamSpec>& specs, const Where& w,
                  const std::set<std::string>& alsoAllowed = {});

/// The value of an optional real key given in t, or nothing.
std::optional<double> optionalReal(const toml::table& t, const std::string& key, const Params& p);

/// root[key] as a table, nullptr when absent; a value that is not a table fails.
const toml::table* subTable(const toml::table& root, const std::string& key, const std::string& file);

/// root[key] as an array of tables (empty when absent); anything else fails.
std::vector<const toml::table*> tableArray(const toml::table& root, const std::string& key, const std::string& file);

} // namespace pellet
