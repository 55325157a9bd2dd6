#pragma once
/// @file probes.hpp
/// The scalars plugins publish for the outputs' time series (a fluid's pressure drop, its
/// iteration counts). Each is declared once with its unit and meaning, then set through the
/// handle the declaration returned, so that a probe is never written under a misspelt name and
/// the output can say what each series is.

#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pellet {

struct ProbeSpec {
    std::string name; ///< "plugin/quantity"
    std::string unit; ///< SI unit, "-" for counts and ratios
    std::string doc;  ///< one line
};

class Probes {
public:
    class Handle {
    public:
        Handle() = default;

    private:
        friend class Probes;
        explicit Handle(std::size_t index) : mIndex(index) {}
        std::size_t mIndex = std::numeric_limits<std::size_t>::max();
    };

    /// A new probe, NaN until set; declaring a name again (a plugin set up twice) returns its
    /// handle if the unit is the same and throws std::logic_error otherwise.
    Handle declare(ProbeSpec spec)
    {
        for (std::size_t k = 0; k < mSpecs.size(); ++k)
            if (mSpecs[k].name == spec.name) {
                if (mSpecs[k].unit != spec.unit)
                    throw std::logic_error("probe " + spec.name + " declared in " + mSpecs[k].unit + " and in " +
                                           spec.unit);
                return Handle(k);
            }
        mSpecs.push_back(std::move(spec));
        mValues.push_back(std::numeric_limits<double>::quiet_NaN());
        return Handle(mSpecs.size() - 1);
    }
    void set(Handle h, double value) { mValues.at(h.mIndex) = value; }

    /// The value of the probe with this name (NaN before it is first set); throws
    /// std::out_of_range naming the declared probes when there is none.
    double at(std::string_view name) const
    {
        for (std::size_t k = 0; k < mSpecs.size(); ++k)
            if (mSpecs[k].name == name) return mValues[k];
        std::string known;
        for (const auto& s : mSpecs) known += (known.empty() ? "" : ", ") + s.name;
        throw std::out_of_range("no probe " + std::string(name) + " (declared: " + (known.empty() ? "none" : known) +
                                ")");
    }
    /// The declarations and the current values, index by index.
    const std::vector<ProbeSpec>& specs() const { return mSpecs; }
    const std::vector<double>& values() const { return mValues; }

private:
    std::vector<ProbeSpec> mSpecs;
    std::vector<double> mValues;
};

} // namespace pellet
