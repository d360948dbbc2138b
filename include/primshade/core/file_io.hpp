// File helpers shared by every module that reads or writes user files.
//
// Contract: a user file is never half-written or clobbered by a failed command. Writers
// write to a temporary name in the destination folder; OutputSet renames them all at the
// end (in the order added, so add the main output last) or removes them if the command
// failed, with the folders it created for them. Replacing an existing file keeps its
// permission bits and owner (as far as this process may set them); an existing file the
// user may not write is an error, not replaced; an output that is a symbolic link writes
// the link's target and keeps the link. Messages name the user's path, never a temporary.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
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
    // parent folder when `createParent` (as for --aov-dir; removed again, when empty, if
    // the set is not committed). A symbolic link is followed to the file it names (which
    // may not exist yet). Throws Error when finalPath is an existing folder, an existing
    // file the user may not write (userMayWrite), or a file already in the set.
    std::filesystem::path add(const std::filesystem::path& finalPath, bool createParent = false);

    // add(), then writer(temporary); an Error from the writer is rethrown with the
    // temporary's name replaced by finalPath, so the message names the user's file.
    void write(const std::filesystem::path& finalPath, const std::function<void(const std::filesystem::path&)>& writer,
               bool createParent = false);

    // Renames every temporary onto its final path, in the order added.
    void commit();

private:
    struct Entry {
        std::filesystem::path temporary;
        std::filesystem::path final;  // where it is renamed to (a link's target)
        std::filesystem::path shown;  // the user's name for it, in messages
    };
    std::vector<Entry> entries_;
    std::vector<std::filesystem::path> createdFolders_;  // deepest last
    bool committed_ = false;
};

// Whether this process may replace the existing file `path` by its permission bits: the
// owner, group or other write bit that applies to the effective user. The superuser,
// whom the kernel lets write anything, needs at least one write bit, so that a file
// marked read-only is never replaced silently. A missing file: true.
bool userMayWrite(const std::filesystem::path& path);

// The file a path names once symbolic links are followed (the last link's target, which
// need not exist); the path itself when it is no link.
std::filesystem::path resolveOutputPath(const std::filesystem::path& path);

// A unique temporary name next to `finalPath` (same folder, hidden, ".tmp" suffix):
// ".NAME.primshade-PID-N.tmp".
std::filesystem::path temporaryPathFor(const std::filesystem::path& finalPath);

// The file name a temporary of temporaryPathFor's was to become ("f_0003.png" for
// ".f_0003.png.primshade-812-0.tmp"), or empty for any other name. For removing what a
// killed process left (`render --skip-existing`): a temporary never carries a final name.
std::string finalNameOfTemporary(std::string_view fileName);

}  // namespace primshade
