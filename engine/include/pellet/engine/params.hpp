#pragma once
/// @file params.hpp
/// Typed parameters of a plugin. A plugin declares its parameters (key, type, unit, default,
/// allowed range, one line of documentation); the scene loader checks a scene's table against
/// that declaration and hands the plugin a Params with every value already of the right type.
/// The engine itself never sees the scene's text format.

#include "pellet/engine/vec3.hpp"

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace pellet {

enum class ParamType { Bool, Int, Real, String, Vector, RealList, StringList };

using ParamValue =
    std::variant<bool, std::int64_t, double, std::string, Vec3, std::vector<double>, std::vector<std::string>>;

/// The declaration of one parameter.
struct ParamSpec {
    std::string key;
    ParamType type = ParamType::Real;
    std::string unit; ///< SI unit, "-" for dimensionless, "" for non-numbers
    std::string doc;
    std::optional<ParamValue> fallback;                    ///< the default; none means the key is required
    double min = -std::numeric_limits<double>::infinity(); ///< for numbers and each list element
    double max = std::numeric_limits<double>::infinity();
    bool minExclusive = false;
    std::vector<std::string> choices; ///< allowed strings, if restricted
    bool optional = false;            ///< may be absent although it has no default
    bool required() const { return !fallback.has_value() && !optional; }
};

/// Shorthand builders for declarations.
ParamSpec realParam(std::string key, std::string unit, std::string doc, std::optional<double> fallback,
                    double min = -std::numeric_limits<double>::infinity(),
                    double max = std::numeric_limits<double>::infinity(), bool minExclusive = false);
ParamSpec intParam(std::string key, std::string doc, std::optional<std::int64_t> fallback, double min, double max);
ParamSpec boolParam(std::string key, std::string doc, bool fallback);
ParamSpec stringParam(std::string key, std::string doc, std::optional<std::string> fallback,
                      std::vector<std::string> choices = {});
ParamSpec vectorParam(std::string key, std::string unit, std::string doc, std::optional<Vec3> fallback);
ParamSpec realListParam(std::string key, std::string unit, std::string doc, std::optional<std::vector<double>> fallback,
                        double min = -std::numeric_limits<double>::infinity(),
                        double max = std::numeric_limits<double>::infinity(), bool minExclusive = false);

std::string typeName(ParamType t);
/// The allowed range of a number as text: "[0, 1]", "> 0", "<= 10", or "" when unbounded.
std::string allowedRange(const ParamSpec& p);

/// A plugin's checked parameters. Values given in the scene are marked as such, so a plugin
/// can tell an explicit value from a default.
class Params {
public:
    void set(const std::string& key, ParamValue v, bool given)
    {
        mValues[key] = std::move(v);
        if (given) mGiven[key] = true;
    }
    template <class T> const T& get(const std::string& key) const
    {
        auto it = mValues.find(key);
        if (it == mValues.end()) throw std::logic_error("parameter '" + key + "' was not declared");
        return std::get<T>(it->second);
    }
    double real(const std::string& key) const { return get<double>(key); }
    std::int64_t integer(const std::string& key) const { return get<std::int64_t>(key); }
    bool flag(const std::string& key) const { return get<bool>(key); }
    const std::string& string(const std::string& key) const { return get<std::string>(key); }
    const Vec3& vector(const std::string& key) const { return get<Vec3>(key); }
    const std::vector<double>& reals(const std::string& key) const { return get<std::vector<double>>(key); }
    bool given(const std::string& key) const { return mGiven.count(key) != 0; }

private:
    std::map<std::string, ParamValue> mValues;
    std::map<std::string, bool> mGiven;
};

/// Thrown by a factory when a combination of parameters is invalid; the loader reports the
/// key's file and line.
struct ParamError : std::runtime_error {
    ParamError(std::string k, const std::string& what) : std::runtime_error(what), key(std::move(k)) {}
    std::string key;
};

/// Thrown while setting a run up (before the first step) when the scene cannot be realised,
/// for example an insertion that does not fit its region: bad input, not a crash.
struct SetupError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

} // namespace pellet
