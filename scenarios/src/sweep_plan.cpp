#include "sweep_plan.hpp"

#include "table_check.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace pellet {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<ParamSpec> sweepParams()
{
    ParamSpec set = stringParam("set", "", std::nullopt);
    set.type = ParamType::StringList;
    set.doc = "overrides of every case, each KEY=VALUE as `pellet run --set` takes it";
    set.fallback = ParamValue(std::vector<std::string>{});
    return {
        stringParam("scene", "the base scene, relative to the sweep file", std::nullopt),
        stringParam("name", "name of the sweep, in its reports; default: the file's stem", std::string{}),
        intParam("seeds", "runs per point of the axes, with seeds first_seed, first_seed + 1, ...", 1, 1, 1e6),
        intParam("first_seed", "the first seed of each point's ensemble", 1, 0, 9.2e18),
        stringParam("seed_key", "the scene key the seed is written to", std::string{"scene.seed"}),
        set,
        intParam("threads", "threads of each case; 0: the cores shared among the cases that run at once", 0, 0, 4096)};
}

std::vector<ParamSpec> analyzeParams()
{
    return {
        realParam("window", "s", "average over the last this many seconds of each case", 2.0, 0.0, kInf, true),
        stringParam("height", "bed height: max_top, top_fraction:F or quantile:Q", std::string{"top_fraction:0.05"}),
        realParam("gravity", "m/s^2", "magnitude of gravity, for the weight of the bed", 9.81, 0.0, kInf),
        optionalParam(realParam("fluid_density", "kg/m^3",
                                "for the buoyant weight; default: the case's [fluid] density (0 without one)",
                                std::nullopt, 0.0, 1e5))};
}

std::vector<ParamSpec> axisParams()
{
    return {stringParam("name", "the axis's column in the results and its name in expressions; default: the key",
                        std::string{}),
            stringParam("key", "the scene key it sets (dotted, as --set); none: an axis only derived keys use",
                        std::string{}),
            optionalParam(stringParam(
                "values", "a list of TOML values (numbers, strings, lists), or give a range instead", std::nullopt)),
            optionalParam(realParam("from", "", "first value of a range (with to and count)", std::nullopt)),
            optionalParam(realParam("to", "", "last value of a range", std::nullopt)),
            intParam("count", "values in the range, ends included", 2, 1, 1e6),
            stringParam("scale", "spacing of the range", std::string{"linear"}, {"linear", "log"}),
            boolParam("integer", "round the range's values to integers (counts)", false),
            stringParam("group", "axes of one group are zipped (equal lengths), groups are crossed; default: the name",
                        std::string{})};
}

std::vector<ParamSpec> derivedParams()
{
    return {stringParam("key", "the scene key it sets", std::nullopt),
            stringParam("value",
                        "a TOML value in which each {expression} is replaced by its number: + - * / ^, ( ), sqrt, "
                        "exp, log, abs over the axes' names and `seed`",
                        std::nullopt)};
}

std::vector<ParamSpec> plotParams()
{
    return {stringParam("kind",
                        "mean: y's ensemble mean and std against x; regime: a map in (x, y), a marker per regime",
                        std::string{"mean"}, {"mean", "regime"}),
            stringParam("x", "a column of results.csv (an axis)", std::nullopt),
            stringParam("y", "a column of results.csv (an axis for a regime map, else a result)", std::nullopt)};
}

// ---------------------------------------------------------------------------------------------
// Arithmetic over the axes

class Parser {
public:
    Parser(const std::string& s, const std::map<std::string, double>& v) : mText(s), mVars(v) {}
    double parse()
    {
        const double v = sum();
        skip();
        if (mPos != mText.size()) error("unexpected '" + mText.substr(mPos, 1) + "'");
        return v;
    }

private:
    [[noreturn]] void error(const std::string& why) const
    {
        throw std::invalid_argument("{" + mText + "}: " + why + " at character " + std::to_string(mPos + 1));
    }
    void skip()
    {
        while (mPos < mText.size() && std::isspace(static_cast<unsigned char>(mText[mPos]))) ++mPos;
    }
    bool take(char c)
    {
        skip();
        if (mPos < mText.size() && mText[mPos] == c) return ++mPos, true;
        return false;
    }
    double sum()
    {
        double v = product();
        for (;;) {
            if (take('+'))
                v += product();
            else if (take('-'))
                v -= product();
            else
                return v;
        }
    }
    double product()
    {
        double v = power();
        for (;;) {
            if (take('*'))
                v *= power();
            else if (take('/'))
                v /= power();
            else
                return v;
        }
    }
    double power()
    {
        const double base = unary();
        return take('^') ? std::pow(base, power()) : base;
    }
    double unary() { return take('-') ? -unary() : take('+') ? unary() : primary(); }
    double primary()
    {
        if (take('(')) {
            const double v = sum();
            if (!take(')')) error("expected ')'");
            return v;
        }
        skip();
        const std::size_t start = mPos;
        if (mPos < mText.size() && (std::isdigit(static_cast<unsigned char>(mText[mPos])) || mText[mPos] == '.')) {
            std::size_t used = 0;
            const double v = std::stod(mText.substr(mPos), &used);
            mPos += used;
            return v;
        }
        while (mPos < mText.size() && (std::isalnum(static_cast<unsigned char>(mText[mPos])) || mText[mPos] == '_'))
            ++mPos;
        const std::string name = mText.substr(start, mPos - start);
        if (name.empty()) error("expected a number, a name or '('");
        if (take('(')) {
            const double x = sum();
            if (!take(')')) error("expected ')'");
            if (name == "sqrt") return std::sqrt(x);
            if (name == "exp") return std::exp(x);
            if (name == "log") return std::log(x);
            if (name == "abs") return std::abs(x);
            error("unknown function '" + name + "' (sqrt, exp, log, abs)");
        }
        const auto it = mVars.find(name);
        if (it == mVars.end()) {
            std::string known;
            for (const auto& [k, v] : mVars) known += (known.empty() ? "" : ", ") + k;
            error("'" + name + "' is not a numeric axis (known: " + known + ")");
        }
        return it->second;
    }

    const std::string& mText;
    const std::map<std::string, double>& mVars;
    std::size_t mPos = 0;
};

// ---------------------------------------------------------------------------------------------
// Axes

/// One value of an axis: the text --set takes, the text of its column, its number (if any).
struct AxisValue {
    std::string toml, column;
    double number = std::nan("");
};

struct Axis {
    std::string name, key, group;
    std::vector<AxisValue> values;
};

std::string tomlString(const std::string& s)
{
    std::string o = "\"";
    for (char c : s) o += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
    return o + "\"";
}

AxisValue valueOf(const toml::node& n)
{
    if (auto v = n.value_exact<std::int64_t>()) return {std::to_string(*v), std::to_string(*v), double(*v)};
    if (auto v = n.value_exact<double>()) return {exactText(*v), exactText(*v), *v};
    if (auto v = n.value_exact<std::string>()) return {tomlString(*v), *v};
    if (auto v = n.value_exact<bool>()) return {*v ? "true" : "false", *v ? "true" : "false"};
    std::ostringstream s;
    s << toml::default_formatter{n, toml::format_flags::none};
    std::string text = s.str();
    return {text, text};
}

Axis readAxis(const toml::table& t, const Where& w)
{
    std::vector<ParamSpec> specs = axisParams(); // `values` may hold any TOML values: read below
    std::erase_if(specs, [](const ParamSpec& s) { return s.key == "values"; });
    const Params p = checkTable(t, specs, w, {"values"});
    Axis a{p.string("name"), p.string("key"), p.string("group"), {}};
    if (a.name.empty()) a.name = a.key;
    if (a.name.empty()) fail(w, t.source(), "name", "an axis needs a name or a key");
    if (a.group.empty()) a.group = a.name;
    const toml::node* values = t.get("values");
    const bool range = t.get("from") || t.get("to");
    if (values && range) fail(w, values->source(), "values", "give either values or a range (from, to, count)");
    if (values) {
        const auto* list = values->as_array();
        if (!list || list->empty()) fail(w, values->source(), "values", "expected a non-empty list");
        for (const auto& v : *list) a.values.push_back(valueOf(v));
        return a;
    }
    if (!t.get("from") || !t.get("to")) fail(w, t.source(), "from", "an axis needs values or from, to and count");
    const double from = p.real("from"), to = p.real("to");
    const auto count = p.integer("count");
    const bool log = p.string("scale") == "log";
    if (log && !(from > 0.0 && to > 0.0)) fail(w, t.source(), "scale", "a log range needs from > 0 and to > 0");
    for (std::int64_t k = 0; k < count; ++k) {
        const double f = count == 1 ? 0.0 : double(k) / double(count - 1);
        double v = log ? from * std::pow(to / from, f) : from + (to - from) * f;
        if (p.flag("integer")) {
            v = std::round(v);
            const std::string text = std::to_string(std::int64_t(v));
            a.values.push_back({text, text, v});
        } else {
            a.values.push_back({exactText(v), exactText(v), v});
        }
    }
    return a;
}

/// Fills {expression} in a derived key's value.
std::string substitute(const std::string& text, const std::map<std::string, double>& vars)
{
    std::string out;
    for (std::size_t k = 0; k < text.size();) {
        const auto open = text.find('{', k);
        if (open == std::string::npos) return out + text.substr(k);
        const auto close = text.find('}', open);
        if (close == std::string::npos) throw std::invalid_argument("a '{' without its '}'");
        out += text.substr(k, open - k) + exactText(evaluate(text.substr(open + 1, close - open - 1), vars));
        k = close + 1;
    }
    return out;
}

struct Derived {
    std::string key, value;
    Where where;
    toml::source_region at;
};

/// The cases: groups crossed in the order they first appear (the first outermost), axes of a
/// group zipped, seeds innermost.
void expand(SweepPlan& plan, const std::vector<Axis>& axes, const std::vector<Derived>& derived, const Overrides& fixed,
            const Params& sweep)
{
    std::vector<std::vector<std::size_t>> groups; // axis indices per group
    std::vector<std::string> groupNames;
    for (std::size_t i = 0; i < axes.size(); ++i) {
        const auto it = std::find(groupNames.begin(), groupNames.end(), axes[i].group);
        if (it == groupNames.end())
            groupNames.push_back(axes[i].group), groups.push_back({i});
        else
            groups[std::size_t(it - groupNames.begin())].push_back(i);
    }
    std::vector<std::size_t> length;
    for (const auto& g : groups) length.push_back(axes[g.front()].values.size());
    std::size_t points = 1;
    for (auto n : length) points *= n;
    const auto seeds = sweep.integer("seeds"), first = sweep.integer("first_seed");
    for (std::size_t point = 0; point < points; ++point) {
        std::vector<std::size_t> pick(groups.size());
        for (std::size_t g = groups.size(), rest = point; g-- > 0; rest /= length[g]) pick[g] = rest % length[g];
        for (std::int64_t s = 0; s < seeds; ++s) {
            SweepCase c;
            c.overrides = fixed;
            std::map<std::string, double> vars;
            std::vector<std::string> values(axes.size());
            for (std::size_t g = 0; g < groups.size(); ++g)
                for (std::size_t i : groups[g]) {
                    const AxisValue& v = axes[i].values[pick[g]];
                    values[i] = v.column;
                    if (!axes[i].key.empty()) c.overrides.emplace_back(axes[i].key, v.toml);
                    if (std::isfinite(v.number)) vars[axes[i].name] = v.number;
                }
            const std::int64_t seed = first + s;
            vars["seed"] = double(seed);
            for (const auto& d : derived) {
                try {
                    c.overrides.emplace_back(d.key, substitute(d.value, vars));
                } catch (const std::invalid_argument& e) {
                    fail(d.where, d.at, "value", e.what());
                }
            }
            c.overrides.emplace_back(sweep.string("seed_key"), std::to_string(seed));
            values.push_back(std::to_string(seed));
            c.values = std::move(values);
            std::ostringstream id;
            id << "case-" << std::setw(4) << std::setfill('0') << plan.cases.size();
            c.id = id.str();
            plan.cases.push_back(std::move(c));
        }
    }
}

} // namespace

double evaluate(const std::string& expression, const std::map<std::string, double>& variables)
{
    return Parser(expression, variables).parse();
}

std::vector<TableDoc> sweepTables()
{
    return {{"[sweep]", "the base scene, the ensemble and what every case shares", sweepParams()},
            {"[analyze]", "how each case's output is analysed (`pellet analyze`'s options)", analyzeParams()},
            {"[[axis]]",
             "one per swept key: `values = [...]` (any TOML values) or a range from, to, count; axes are crossed "
             "unless they share a group",
             axisParams()},
            {"[[derived]]", "a key computed from the axes of each case", derivedParams()},
            {"[[plot]]", "a picture of results.csv", plotParams()}};
}

SweepPlan loadSweep(const std::filesystem::path& file) { return loadSweepText(readTextFile(file, "sweep"), file); }

SweepPlan loadSweepText(const std::string& text, const std::filesystem::path& file)
{
    const std::string name = file.string();
    const toml::table root = parseToml(text, name);
    for (const auto& [k, v] : root) {
        const std::string key(k.str());
        if (key != "sweep" && key != "analyze" && key != "axis" && key != "derived" && key != "plot")
            fail(Where{name, "", k.source()}, k.source(), key,
                 "unknown table (known: [sweep], [analyze], [[axis]], [[derived]], [[plot]])");
    }
    const toml::table* sweepTable = subTable(root, "sweep", name);
    if (!sweepTable) throw SceneError(name + ": no [sweep] table (it names the base scene: [sweep] scene = \"...\")");
    const Params sweep = checkTable(*sweepTable, sweepParams(), Where{name, "[sweep]", sweepTable->source()});

    SweepPlan plan;
    plan.file = file;
    plan.sceneAsWritten = sweep.string("scene");
    plan.scene = file.parent_path() / plan.sceneAsWritten;
    plan.name = sweep.string("name").empty() ? file.stem().string() : sweep.string("name");
    plan.threads = int(sweep.integer("threads"));
    if (!std::filesystem::is_regular_file(plan.scene))
        fail(Where{name, "[sweep]", sweepTable->source()}, sweepTable->get("scene")->source(), "scene",
             "no such scene file: " + plan.scene.string());
    Overrides fixed;
    for (const auto& s : sweep.get<std::vector<std::string>>("set")) {
        const auto eq = s.find('=');
        if (eq == std::string::npos || eq == 0)
            fail(Where{name, "[sweep]", sweepTable->source()}, sweepTable->get("set")->source(), "set",
                 "'" + s + "': expected KEY=VALUE");
        fixed.emplace_back(s.substr(0, eq), s.substr(eq + 1));
    }
    if (const toml::table* t = subTable(root, "analyze", name)) {
        const Params a = checkTable(*t, analyzeParams(), Where{name, "[analyze]", t->source()});
        plan.analysis = {a.real("window"), a.string("height"), a.real("gravity"),
                         t->get("fluid_density") ? a.real("fluid_density") : -1.0};
    }
    std::vector<Axis> axes;
    for (const toml::table* t : tableArray(root, "axis", name)) {
        axes.push_back(readAxis(*t, Where{name, "[[axis]]", t->source()}));
        for (std::size_t i = 0; i + 1 < axes.size(); ++i)
            if (axes[i].name == axes.back().name)
                fail(Where{name, "[[axis]]", t->source()}, t->source(), "name",
                     "two axes named '" + axes.back().name + "'");
        for (std::size_t i = 0; i + 1 < axes.size(); ++i)
            if (axes[i].group == axes.back().group && axes[i].values.size() != axes.back().values.size())
                fail(Where{name, "[[axis]]", t->source()}, t->source(), "group",
                     "zipped with '" + axes[i].name + "' (group '" + axes[i].group + "'), so it needs its " +
                         std::to_string(axes[i].values.size()) + " values, not " +
                         std::to_string(axes.back().values.size()));
    }
    std::vector<Derived> derived;
    for (const toml::table* t : tableArray(root, "derived", name)) {
        const Where w{name, "[[derived]]", t->source()};
        const Params d = checkTable(*t, derivedParams(), w);
        derived.push_back({d.string("key"), d.string("value"), w, t->get("value")->source()});
    }
    for (const toml::table* t : tableArray(root, "plot", name)) {
        const Params p = checkTable(*t, plotParams(), Where{name, "[[plot]]", t->source()});
        plan.plots.push_back({p.string("kind"), p.string("x"), p.string("y")});
    }
    for (const auto& a : axes) plan.columns.push_back(a.name);
    plan.columns.push_back("seed");
    for (const auto& c : plan.columns)
        if (std::count(plan.columns.begin(), plan.columns.end(), c) > 1)
            throw SceneError(name + ": an axis is named 'seed', the column of the seeds: rename it");
    expand(plan, axes, derived, fixed, sweep);
    return plan;
}

} // namespace pellet
