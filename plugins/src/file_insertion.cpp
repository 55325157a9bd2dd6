// The file insertion: particles read from a CSV file (plain or gzip-compressed), refused with
// the line when anything would load silently wrong (docs/reliability.md).
#include "builtin_parts.hpp"

#include "pellet/engine/world.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <unordered_map>

namespace pellet {

namespace {

/// Reads a CSV file of particles: a header naming the columns id, x, y, z, radius, vx, vy, vz
/// (in any order; other columns are ignored), then one row per particle. zlib reads plain
/// files too. Anything that would load silently wrong is refused with the line: a missing or
/// repeated column, a row of another length, a field that is not a finite number, a NUL byte,
/// a compressed stream cut short.
class FileInsertion final : public Plugin {
public:
    FileInsertion(std::string path, std::uint16_t material, double density)
        : mPath(std::move(path)), mMaterial(material), mDensity(density)
    {
    }
    std::string_view name() const override { return "file insertion"; }
    void setup(World& w, bool restarting) override
    {
        if (restarting) return;
        const std::string text = readWhole();
        std::vector<std::pair<long, ParticleInit>> rows;
        std::vector<std::size_t> lines; // of each row
        std::size_t line = 0, start = 0;
        std::array<std::size_t, 8> column{};
        std::size_t width = 0;
        while (start < text.size()) {
            const std::size_t end = std::min(text.find('\n', start), text.size());
            const std::string s = text.substr(start, end - start);
            start = end + 1;
            ++line;
            if (s.find('\0') != std::string::npos) fail(line, "a NUL byte (a damaged file?)");
            const std::vector<std::string> fields = splitFields(s);
            if (line == 1) {
                column = headerColumns(fields, width);
                continue;
            }
            if (fields.size() == 1 && fields[0].empty()) continue; // a blank line
            if (fields.size() != width)
                fail(line, std::to_string(fields.size()) + " fields where the header has " + std::to_string(width));
            std::array<double, 8> v{};
            for (std::size_t k = 0; k < 8; ++k) v[k] = number(fields[column[k]], line, kColumns[k]);
            if (!(v[4] > 0.0)) fail(line, "radius " + fields[column[4]] + " is not positive");
            if (v[0] != std::floor(v[0])) fail(line, "id " + fields[column[0]] + " is not an integer");
            ParticleInit p;
            p.position = {v[1], v[2], v[3]};
            p.radius = v[4];
            p.velocity = {v[5], v[6], v[7]};
            p.density = mDensity;
            p.material = mMaterial;
            rows.push_back({long(v[0]), p});
            lines.push_back(line);
        }
        if (rows.empty()) throw SetupError("insertion: " + mPath + " holds no particles");
        refusePassingThrough(rows, lines);
        refuseOutsideWalls(w, rows, lines);
        // pellet's ids are dense from 0; keep the file's order of ids.
        std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
        for (const auto& r : rows) w.particles.add(r.second);
    }

private:
    static constexpr std::array<const char*, 8> kColumns = {"id", "x", "y", "z", "radius", "vx", "vy", "vz"};

    [[noreturn]] void fail(std::size_t line, const std::string& why) const
    {
        throw SetupError("insertion: " + mPath + ":" + std::to_string(line) + ": " + why);
    }

    /// Two spheres that overlap by more than the smaller radius would stop the run at its first
    /// step as passing through each other (the engine's test): refused here, with both lines.
    /// Smaller overlaps, as a settled bed from another code has, are kept. A hash of cells of
    /// the largest diameter finds the candidates.
    void refusePassingThrough(const std::vector<std::pair<long, ParticleInit>>& rows,
                              const std::vector<std::size_t>& lines) const
    {
        double rmax = 0.0;
        for (const auto& r : rows) rmax = std::max(rmax, r.second.radius);
        const double h = 2.0 * rmax;
        auto key = [h](const Vec3& x, int dx, int dy, int dz) {
            const auto c = [h](double v, int d) { return std::int64_t(std::floor(v / h)) + d; };
            return (std::uint64_t(c(x.x, dx)) * 73856093ULL) ^ (std::uint64_t(c(x.y, dy)) * 19349663ULL) ^
                   (std::uint64_t(c(x.z, dz)) * 83492791ULL);
        };
        std::unordered_multimap<std::uint64_t, std::size_t> cells;
        for (std::size_t i = 0; i < rows.size(); ++i) {
            const ParticleInit& a = rows[i].second;
            for (int dx = -1; dx <= 1; ++dx)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dz = -1; dz <= 1; ++dz) {
                        const auto [lo, hi] = cells.equal_range(key(a.position, dx, dy, dz));
                        for (auto it = lo; it != hi; ++it) {
                            const ParticleInit& b = rows[it->second].second;
                            const double overlap = a.radius + b.radius - norm(a.position - b.position);
                            if (overlap > std::min(a.radius, b.radius))
                                fail(lines[i], "this sphere overlaps the one of line " +
                                                   std::to_string(lines[it->second]) + " by " +
                                                   std::to_string(overlap) +
                                                   " m, more than the smaller radius (two spheres in one place?)");
                        }
                    }
            cells.emplace(key(a.position, 0, 0, 0), i);
        }
    }

    /// A centre beyond a wall's surface (an overlap with it of more than the radius) puts the
    /// sphere outside the domain: the run would stop at its first step. Refused with the line.
    void refuseOutsideWalls(const World& w, const std::vector<std::pair<long, ParticleInit>>& rows,
                            const std::vector<std::size_t>& lines) const
    {
        for (std::size_t i = 0; i < rows.size(); ++i) {
            const ParticleInit& a = rows[i].second;
            for (std::size_t k = 0; k < w.walls.size(); ++k) {
                double delta = 0.0;
                Vec3 normal;
                if (w.walls[k]->touch(a.position, a.radius, delta, normal) && delta > a.radius)
                    fail(lines[i], "this sphere's centre lies beyond wall " + std::to_string(k) + " (" +
                                       w.walls[k]->describe() + "): it overlaps the wall by " + std::to_string(delta) +
                                       " m, more than its radius");
            }
        }
    }

    /// The whole (decompressed) file; a stream that ends before its end is an error.
    std::string readWhole() const
    {
        gzFile f = gzopen(mPath.c_str(), "rb");
        if (!f) throw SetupError("insertion: cannot open '" + mPath + "'");
        std::string text;
        char buf[1 << 16];
        int n;
        while ((n = gzread(f, buf, sizeof buf)) > 0) text.append(buf, std::size_t(n));
        int code = Z_OK;
        const char* message = gzerror(f, &code);
        const std::string why = n < 0 ? std::string(message) : std::string();
        // gzclose reports a compressed stream cut short (Z_BUF_ERROR).
        const int closed = gzclose(f);
        if (n < 0 || closed != Z_OK)
            throw SetupError("insertion: " + mPath + ": the file ends before its data does (" +
                             (why.empty() ? "a truncated compressed stream" : why) + ")");
        return text;
    }

    static std::vector<std::string> splitFields(const std::string& s)
    {
        std::vector<std::string> out;
        std::size_t start = 0;
        for (;;) {
            const std::size_t comma = s.find(',', start);
            std::string f = s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
            const auto a = f.find_first_not_of(" \t\r"), b = f.find_last_not_of(" \t\r");
            out.push_back(a == std::string::npos ? std::string() : f.substr(a, b - a + 1));
            if (comma == std::string::npos) return out;
            start = comma + 1;
        }
    }

    /// Where each of kColumns is in the header.
    std::array<std::size_t, 8> headerColumns(const std::vector<std::string>& names, std::size_t& width) const
    {
        std::array<std::size_t, 8> at{};
        width = names.size();
        for (std::size_t k = 0; k < 8; ++k) {
            const auto hit = std::find(names.begin(), names.end(), kColumns[k]);
            if (hit == names.end())
                fail(1, std::string("the header has no column '") + kColumns[k] +
                            "' (it needs id, x, y, z, radius, vx, vy, vz, in any order)");
            if (std::find(hit + 1, names.end(), kColumns[k]) != names.end())
                fail(1, std::string("the header names '") + kColumns[k] + "' twice");
            at[k] = std::size_t(hit - names.begin());
        }
        return at;
    }

    double number(const std::string& field, std::size_t line, const char* what) const
    {
        char* end = nullptr;
        const double v = std::strtod(field.c_str(), &end);
        if (field.empty() || end != field.c_str() + field.size() || !std::isfinite(v))
            fail(line, std::string("column '") + what + "': '" + field + "' is not a finite number");
        return v;
    }

    std::string mPath;
    std::uint16_t mMaterial;
    double mDensity;
};

} // namespace

std::unique_ptr<Plugin> makeFileInsertion(const std::string& path, std::uint16_t material, double density)
{
    return std::make_unique<FileInsertion>(path, material, density);
}

} // namespace pellet
