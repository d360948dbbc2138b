// File helpers shared by every module that reads or writes user files.
//
// Contract: a user file is never half-written or clobbered by a failed command. Writers
// write to a temporary name in the destination folder; OutputSet renames them all at the
// end (in the order added, so add the main output last) or removes them if the command
// failed.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace primshade {

// Whole file as bytes. Throws Error when it cannot be read or is larger than maxBytes.
std::string readFileLimited(const std::filesystem::path& path, std::size_t maxBytes);

// Writes bytes to `path` atomically (temporary file in the same folder, then rename).
void writeFileAtomic(const std::filesystem::path& path, std::string_view bytes);

// A set of outputs committed together.
class OutputSet {
public:
    OutputSet() = default;
    OutputSet(const OutputSet&) = delete;
    OutputSet& operator=(const OutputSet&) = delete;
    ~OutputSet();  // removes every temporary not yet committed

    // Registers `finalPath` and returns the temporary path to write it to. Creates the
    // parent folder when `createParent` (as for --aov-dir). Throws Error when finalPath
    // is an existing folder.
    std::filesystem::path add(const std::filesystem::path& finalPath, bool createParent = false);

    // Renames every temporary onto its final path, in the order added.
    void commit();

private:
    struct Entry {
        std::filesystem::path temporary;
        std::filesystem::path final;
    };
    std::vector<Entry> entries_;
    bool committed_ = false;
};

// A unique temporary name next to `finalPath` (same folder, hidden, ".tmp" suffix).
std::filesystem::path temporaryPathFor(const std::filesystem::path& finalPath);

}  // namespace primshade
