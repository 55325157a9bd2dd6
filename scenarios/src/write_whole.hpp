#pragma once
// A text file written whole or not at all: under a temporary name, renamed into place once
// written and flushed without error, so that a full disk leaves the earlier file (if any) and
// an error, never a truncated file under the final name.

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace pellet {

inline void writeWholeFile(const std::filesystem::path& path, const std::string& text)
{
    const std::filesystem::path partial = path.string() + ".partial";
    {
        std::ofstream out(partial, std::ios::binary);
        out << text;
        out.flush();
        if (!out) {
            std::error_code ec;
            std::filesystem::remove(partial, ec);
            throw std::runtime_error(path.string() + ": cannot write (the disk is full or the folder not writable)");
        }
    }
    std::filesystem::rename(partial, path);
}

} // namespace pellet
