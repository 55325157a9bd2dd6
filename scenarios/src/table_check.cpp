#include "table_check.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace pellet {

[[noreturn]] void fail(const Where& w, const toml::source_region& at, const std::string& key, const std::string& why)
{
    std::ostringstream s;
    // A value given with --set has no place in the file (parsed as "--set" or made here).
    const bool fromCommandLine = at.begin.line == 0 || (at.path && *at.path == "--set");
    if (fromCommandLine)
        s << w.file << ": " << w.table;
    else
        s << w.file << ':' << at.begin.line << ':' << at.begin.column << ": " << w.table;
    if (!key.empty()) s << ": key '" << key << "'" << (fromCommandLine ? " (from --set)" : "");
    s << ": " << why;
    throw SceneError(s.str());
}

std::string exactText(double v)
{
    char buffer[32];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
    return std::string(buffer, end);
}

namespace {

double number(const toml::node& n, const Where& w, const ParamSpec& p)
{
    if (auto v = n.value_exact<double>()) return *v;
    if (auto v = n.value_exact<int64_t>()) return double(*v);
    fail(w, n.source(), p.key, "expected a number");
}

void checkFinite(double v, const toml::node& n, const Where& w, const ParamSpec& p)
{
    if (!std::isfinite(v)) fail(w, n.source(), p.key, "value " + exactText(v) + " is not a finite number");
}

void checkRange(double v, const toml::node& n, const Where& w, const ParamSpec& p)
{
    checkFinite(v, n, w, p); // an unbounded range is still one of finite numbers
    const bool below = p.minExclusive ? !(v > p.min) : !(v >= p.min);
    if (below || v > p.max) {
        std::ostringstream s;
        s << "value " << exactText(v) << " is out of range; allowed: " << allowedRange(p);
        if (!p.unit.empty() && p.unit != "-") s << " " << p.unit;
        fail(w, n.source(), p.key, s.str());
    }
}

ParamValue convert(const toml::node& n, const Where& w, const ParamSpec& p)
{
    switch (p.type) {
    case ParamType::Bool:
        if (auto v = n.value_exact<bool>()) return *v;
        fail(w, n.source(), p.key, "expected true or false");
    case ParamType::Int: {
        auto v = n.value_exact<int64_t>();
        if (!v) fail(w, n.source(), p.key, "expected an integer");
        checkRange(double(*v), n, w, p);
        return *v;
    }
    case ParamType::Real: {
        const double v = number(n, w, p);
        checkRange(v, n, w, p);
        return v;
    }
    case ParamType::String: {
        auto v = n.value_exact<std::string>();
        if (!v) fail(w, n.source(), p.key, "expected a string");
        if (!p.choices.empty() && std::find(p.choices.begin(), p.choices.end(), *v) == p.choices.end()) {
            std::string all;
            for (const auto& c : p.choices) all += (all.empty() ? "" : ", ") + c;
            const std::string near = closestMatch(*v, p.choices);
            fail(w, n.source(), p.key,
                 "unknown value '" + *v + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)") +
                     "; allowed: " + all);
        }
        return *v;
    }
    case ParamType::Vector: {
        auto* a = n.as_array();
        if (!a || a->size() != 3) fail(w, n.source(), p.key, "expected an array of 3 numbers [x, y, z]");
        Vec3 v;
        for (int k = 0; k < 3; ++k) {
            v[k] = number((*a)[std::size_t(k)], w, p);
            checkFinite(v[k], (*a)[std::size_t(k)], w, p);
        }
        return v;
    }
    case ParamType::RealList: {
        auto* a = n.as_array();
        if (!a) fail(w, n.source(), p.key, "expected an array of numbers");
        std::vector<double> v;
        for (const auto& e : *a) {
            v.push_back(number(e, w, p));
            checkRange(v.back(), e, w, p);
        }
        return v;
    }
    case ParamType::StringList: {
        auto* a = n.as_array();
        if (!a) fail(w, n.source(), p.key, "expected an array of strings");
        std::vector<std::string> v;
        for (const auto& e : *a) {
            auto s = e.value_exact<std::string>();
            if (!s) fail(w, e.source(), p.key, "expected an array of strings");
            v.push_back(*s);
        }
        return v;
    }
    }
    fail(w, n.source(), p.key, "unsupported type");
}

} // namespace

std::string readTextFile(const std::filesystem::path& path, const std::string& what)
{
    std::ifstream in(path, std::ios::binary);
    if (!in) throw SceneError(path.string() + ": cannot open the " + what + " file");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

toml::table parseToml(const std::string& text, const std::string& file)
{
    try {
        return toml::parse(text, std::string_view{file});
    } catch (const toml::parse_error& e) {
        std::ostringstream s;
        s << file << ':' << e.source().begin.line << ':' << e.source().begin.column
          << ": syntax error: " << e.description();
        throw SceneError(s.str());
    }
}

Params checkTable(const toml::table& t, const std::vector<ParamSpec>& specs, const Where& w,
                  const std::set<std::string>& alsoAllowed)
{
    std::vector<std::string> known(alsoAllowed.begin(), alsoAllowed.end());
    for (const auto& s : specs) known.push_back(s.key);
    for (const auto& [k, v] : t) {
        const std::string key(k.str());
        if (std::find(known.begin(), known.end(), key) != known.end()) continue;
        const std::string near = closestMatch(key, known);
        std::string all;
        for (const auto& c : known) all += (all.empty() ? "" : ", ") + c;
        fail(w, k.source(), key,
             "unknown key" + (near.empty() ? "" : " (did you mean '" + near + "'?)") + "; known keys: " + all);
    }
    Params out;
    for (const auto& s : specs) {
        if (const toml::node* n = t.get(s.key)) {
            out.set(s.key, convert(*n, w, s), true);
        } else if (s.fallback) {
            out.set(s.key, *s.fallback, false);
        } else if (s.required()) {
            fail(w, t.source(), s.key,
                 "missing required key (" + typeName(s.type) + (s.unit.empty() || s.unit == "-" ? "" : ", " + s.unit) +
                     ")");
        }
    }
    return out;
}

std::optional<double> optionalReal(const toml::table& t, const std::string& key, const Params& p)
{
    if (!t.get(key)) return std::nullopt;
    return p.real(key);
}

const toml::table* subTable(const toml::table& root, const std::string& key, const std::string& file)
{
    const toml::node* n = root.get(key);
    if (!n) return nullptr;
    if (auto* t = n->as_table()) return t;
    Where w{file, "[" + key + "]", n->source()};
    fail(w, n->source(), "", "must be a table: write [" + key + "]");
}

std::vector<const toml::table*> tableArray(const toml::table& root, const std::string& key, const std::string& file)
{
    std::vector<const toml::table*> out;
    const toml::node* n = root.get(key);
    if (!n) return out;
    auto* a = n->as_array();
    if (!a || !a->is_array_of_tables()) {
        Where w{file, "[[" + key + "]]", n->source()};
        fail(w, n->source(), "", "must be an array of tables: write [[" + key + "]] before each entry");
    }
    for (const auto& e : *a) out.push_back(e.as_table());
    return out;
}

} // namespace pellet
