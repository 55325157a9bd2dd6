#include "info.hpp"

#include "scene.hpp"
#include "session.hpp"
#include "sweep_plan.hpp"
#include "table_check.hpp"

#include "pellet/fluid/drag.hpp"
#include "pellet/plugins/builtin.hpp"

#include <tbb/info.h>

#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <type_traits>
#include <variant>

namespace pellet::cli {

namespace {

/// Text in Markdown's code quotes (appended piecewise: gcc 12 warns, wrongly, of an overlapping
/// copy in "`" + s + "`").
std::string code(const std::string& text)
{
    std::string out(1, '`');
    out += text;
    out += '`';
    return out;
}

/// A key's allowed values: its choices (quoted in Markdown) or its numeric range.
std::string allowedValues(const ParamSpec& p, bool markdown)
{
    if (p.choices.empty()) return allowedRange(p);
    std::string out;
    for (const auto& c : p.choices) {
        if (!out.empty()) out += ", ";
        out += markdown ? code(c) : c;
    }
    return out;
}

/// A value as it would be written in TOML (lists of strings abbreviated).
std::string tomlText(const ParamValue& v)
{
    std::ostringstream s;
    s << std::setprecision(6);
    std::visit(
        [&](const auto& x) {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, bool>)
                s << (x ? "true" : "false");
            else if constexpr (std::is_same_v<T, std::string>)
                s << '"' << x << '"';
            else if constexpr (std::is_same_v<T, Vec3>)
                s << '[' << x.x << ", " << x.y << ", " << x.z << ']';
            else if constexpr (std::is_same_v<T, std::vector<double>>) {
                s << '[';
                for (std::size_t k = 0; k < x.size(); ++k) s << (k ? ", " : "") << x[k];
                s << ']';
            } else if constexpr (std::is_same_v<T, std::vector<std::string>>)
                s << "[...]";
            else
                s << x;
        },
        v);
    return s.str();
}

void markdownTable(const std::string& title, const std::string& doc, const std::vector<ParamSpec>& params)
{
    std::cout << "\n### " << title << "\n\n" << doc << "\n\n";
    if (params.empty()) return;
    std::cout << "| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n";
    for (const auto& p : params)
        std::cout << "| `" << p.key << "` | " << typeName(p.type) << " | " << p.unit << " | "
                  << (p.fallback ? code(tomlText(*p.fallback)) : (p.optional ? "(see meaning)" : "**required**"))
                  << " | " << allowedValues(p, true) << " | " << p.doc << " |\n";
}

void plainTable(const std::string& title, const std::string& doc, const std::vector<ParamSpec>& params)
{
    std::cout << "  " << title << ": " << doc << "\n";
    for (const auto& p : params) {
        const std::string allowed = allowedValues(p, false);
        std::cout << "      " << std::left << std::setw(28) << p.key << typeName(p.type)
                  << (p.unit.empty() || p.unit == "-" ? "" : " [" + p.unit + "]")
                  << (p.fallback ? " = " + tomlText(*p.fallback) : (p.optional ? "" : " (required)"))
                  << (allowed.empty() ? "" : "; allowed: " + allowed) << "\n";
    }
}

/// One heading per group of entries: "## `[[wall]]`: ..." in Markdown, "walls (...):" in plain.
void heading(bool markdown, const std::string& markdownText, const std::string& plainText)
{
    std::cout << "\n" << (markdown ? markdownText : plainText) << "\n";
}

template <class Product> void factories(bool markdown, const FactoryTable<Product>& table, const std::string& key)
{
    for (const auto& [name, f] : table.all())
        (markdown ? markdownTable : plainTable)(markdown ? key + " = \"" + name + "\"" : name, f.doc, f.params);
}

void plugins(bool markdown, const Registry& r)
{
    struct KindDoc {
        PluginKind kind;
        const char* label;
        const char* key;
    };
    const KindDoc kinds[] = {{PluginKind::Insertion, "[[insert]]", "type"},
                             {PluginKind::BodyForce, "[gravity]", "type"},
                             {PluginKind::Fluid, "[fluid]", "model"},
                             {PluginKind::Output, "[output]", "type"},
                             {PluginKind::Checkpoint, "[checkpoint]", "type"}};
    for (const auto& [kind, label, key] : kinds) {
        auto it = r.plugins.find(kind);
        if (it == r.plugins.end()) continue;
        const std::string kindText(kindName(kind));
        heading(markdown, "## `" + std::string(label) + "`: " + kindText + " plugins (key `" + key + "`)",
                kindText + " plugins (" + label + " " + key + " = ...):");
        factories(markdown, it->second, key);
    }
}

void dragLaws(bool markdown)
{
    heading(markdown,
            "## `[fluid] drag`: the built-in drag laws (docs/fluid.md, \"Drag laws\")\n\n"
            "| `drag` | validity and source |\n|---|---|",
            "drag laws ([fluid] drag = ...; or a user's library, drag_library = ...):");
    for (const auto& law : fluid::builtinDragLaws()) {
        std::string constants; // the [fluid] keys that set the law's constants, with their values
        for (const auto& c : law.constants)
            constants += (constants.empty() ? "; constants: " : ", ") + law.key(c) + " = " + exactText(c.fallback);
        if (markdown)
            std::cout << "| `" << law.name << "` | " << law.doc << constants << " |\n";
        else
            std::cout << "  " << std::left << std::setw(18) << law.name << law.doc << constants << "\n";
    }
}

} // namespace

void printInfo(bool markdown, bool sweepKeys)
{
    const auto table = markdown ? markdownTable : plainTable;
    if (sweepKeys) {
        std::cout << "# Sweep file reference\n\nGenerated by `pellet info --markdown --sweep` from the declarations in "
                     "the code (do not edit by hand; `tests/scenarios` checks that this file is current). The guide: "
                     "docs/sweeps.md.\n";
        for (const auto& t : sweepTables()) table(t.table, t.doc, t.params);
        return;
    }
    if (markdown)
        std::cout
            << "# TOML reference\n\nGenerated by `pellet info --markdown` from the declarations in the code (do not "
               "edit by hand; `tests/scenarios` checks that this file is current). SI units throughout.\n\n"
               "## The scene's own tables\n";
    else
        std::cout << "pellet " << pelletVersion() << "\nthreads available: " << tbb::info::default_concurrency()
                  << "\n\nscene tables:\n";
    for (const auto& t : sceneTables()) table(t.table, t.doc, t.params);
    const Registry& r = builtinRegistry();
    heading(markdown, "## `[contact]`: the contact law (key `law`, default `hertz_mindlin`)",
            "contact laws ([contact] law = ...):");
    factories(markdown, r.contactLaws, "law");
    heading(markdown, "## `[[wall]]`: walls (key `type`)", "walls ([[wall]] type = ...):");
    factories(markdown, r.walls, "type");
    plugins(markdown, r);
    dragLaws(markdown);
}

} // namespace pellet::cli
