#include "pellet/engine/params.hpp"

#include <cmath>
#include <sstream>

namespace pellet {

namespace {
ParamSpec spec(std::string key, ParamType type, std::string unit, std::string doc)
{
    ParamSpec s;
    s.key = std::move(key);
    s.type = type;
    s.unit = std::move(unit);
    s.doc = std::move(doc);
    return s;
}
} // namespace

ParamSpec realParam(std::string key, std::string unit, std::string doc, std::optional<double> fallback, double min,
                    double max, bool minExclusive)
{
    ParamSpec s = spec(std::move(key), ParamType::Real, std::move(unit), std::move(doc));
    if (fallback) s.fallback = *fallback;
    s.min = min;
    s.max = max;
    s.minExclusive = minExclusive;
    return s;
}

ParamSpec intParam(std::string key, std::string doc, std::optional<std::int64_t> fallback, double min, double max)
{
    ParamSpec s = spec(std::move(key), ParamType::Int, "-", std::move(doc));
    if (fallback) s.fallback = *fallback;
    s.min = min;
    s.max = max;
    return s;
}

ParamSpec boolParam(std::string key, std::string doc, bool fallback)
{
    ParamSpec s = spec(std::move(key), ParamType::Bool, "", std::move(doc));
    s.fallback = fallback;
    return s;
}

ParamSpec stringParam(std::string key, std::string doc, std::optional<std::string> fallback,
                      std::vector<std::string> choices)
{
    ParamSpec s = spec(std::move(key), ParamType::String, "", std::move(doc));
    if (fallback) s.fallback = *fallback;
    s.choices = std::move(choices);
    return s;
}

ParamSpec vectorParam(std::string key, std::string unit, std::string doc, std::optional<Vec3> fallback)
{
    ParamSpec s = spec(std::move(key), ParamType::Vector, std::move(unit), std::move(doc));
    if (fallback) s.fallback = *fallback;
    return s;
}

ParamSpec realListParam(std::string key, std::string unit, std::string doc, std::optional<std::vector<double>> fallback,
                        double min, double max, bool minExclusive)
{
    ParamSpec s = spec(std::move(key), ParamType::RealList, std::move(unit), std::move(doc));
    if (fallback) s.fallback = *fallback;
    s.min = min;
    s.max = max;
    s.minExclusive = minExclusive;
    return s;
}

std::string typeName(ParamType t)
{
    switch (t) {
    case ParamType::Bool:
        return "boolean";
    case ParamType::Int:
        return "integer";
    case ParamType::Real:
        return "number";
    case ParamType::String:
        return "string";
    case ParamType::Vector:
        return "array of 3 numbers";
    case ParamType::RealList:
        return "array of numbers";
    case ParamType::StringList:
        return "array of strings";
    }
    return "?";
}

std::string allowedRange(const ParamSpec& p)
{
    std::ostringstream s;
    s.precision(6);
    const bool lo = std::isfinite(p.min), hi = std::isfinite(p.max);
    if (lo && hi)
        s << (p.minExclusive ? "(" : "[") << p.min << ", " << p.max << "]";
    else if (lo)
        s << (p.minExclusive ? "> " : ">= ") << p.min;
    else if (hi)
        s << "<= " << p.max;
    return s.str();
}

} // namespace pellet
