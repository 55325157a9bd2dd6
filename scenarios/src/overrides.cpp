#include "overrides.hpp"

#include "scene.hpp"

#include <algorithm>
#include <cctype>

namespace pellet {

using namespace std::string_view_literals;

namespace {

std::vector<std::string> splitPath(const std::string& path)
{
    std::vector<std::string> parts;
    std::size_t start = 0;
    for (std::size_t dot; (dot = path.find('.', start)) != std::string::npos; start = dot + 1)
        parts.push_back(path.substr(start, dot - start));
    parts.push_back(path.substr(start));
    return parts;
}

/// A --set value as a TOML node: what `k = VALUE` parses to, or the text as a string.
toml::table parsedValue(const std::string& value)
{
    try {
        return toml::parse("k = " + value, "--set"sv);
    } catch (const toml::parse_error&) {
        toml::table t;
        t.insert("k", value);
        return t;
    }
}

} // namespace

/// Applies one --set KEY=VALUE to the parsed scene (tables made where missing; an array of
/// tables entered by index or by a table's `name`).
void applyOverride(toml::table& root, const std::string& key, const std::string& value, const std::string& file)
{
    auto bad = [&](const std::string& why) { throw SceneError(file + ": --set " + key + "=" + value + ": " + why); };
    const std::vector<std::string> parts = splitPath(key);
    if (key.empty() || std::any_of(parts.begin(), parts.end(), [](const auto& p) { return p.empty(); }))
        bad("expected a dotted path such as fluid.inlet_velocity or insert.0.count");
    toml::table* table = &root;
    for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
        toml::node* next = table->get(parts[k]);
        if (!next) next = &table->insert(parts[k], toml::table{}).first->second;
        if (auto* t = next->as_table()) {
            table = t;
            continue;
        }
        auto* array = next->as_array();
        if (!array) bad("'" + parts[k] + "' is a value, not a table");
        if (k + 2 >= parts.size())
            bad("[[" + parts[k] + "]] is a list of tables: name one by its index or name and a key, as " + parts[k] +
                ".0.KEY");
        const std::string& pick = parts[++k];
        toml::table* found = nullptr;
        const bool index = std::all_of(pick.begin(), pick.end(), [](char c) { return std::isdigit(c); });
        for (std::size_t i = 0; i < array->size(); ++i) {
            auto* t = (*array)[i].as_table();
            if (!t) continue;
            const auto name = (*t)["name"].value<std::string>();
            if (index ? std::to_string(i) == pick : name && *name == pick) found = t;
        }
        if (!found)
            bad("[[" + parts[k - 1] + "]] has no " +
                (index ? "table #" + pick + " (counted from 0)" : "table named '" + pick + "'"));
        table = found;
    }
    if (parts.size() < 2) bad("expected a dotted path such as fluid.inlet_velocity (a table and its key)");
    toml::table parsed = parsedValue(value);
    table->insert_or_assign(parts.back(), std::move(*parsed.get("k")));
}

} // namespace pellet
