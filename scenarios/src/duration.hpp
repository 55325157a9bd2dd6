#pragma once
// A duration for progress lines and ETAs: seconds below 2 min, minutes below 2 h, then hours.

#include <iomanip>
#include <sstream>
#include <string>

namespace pellet::cli {

inline std::string durationText(double seconds)
{
    std::ostringstream s;
    s << std::fixed << std::setprecision(seconds < 120 ? 0 : 1);
    if (seconds < 120)
        s << seconds << " s";
    else if (seconds < 7200)
        s << seconds / 60 << " min";
    else
        s << seconds / 3600 << " h";
    return s.str();
}

} // namespace pellet::cli
