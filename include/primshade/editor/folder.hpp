// The editor's file dialogs without a window: the folder they show, its listing, and how
// a typed path is read. Paths typed in a dialog are relative to the folder it shows (the
// document's folder), not the process's working directory.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace primshade::editor {

struct FolderEntry {
    std::string name;     // the entry's file name
    bool folder = false;  // a sub-folder (one can go into it)
    bool operator==(const FolderEntry&) const = default;
};

// The entries of `folder`: its sub-folders, then the files whose extension (compared
// without case) is one of `extensions` (".json"; empty: every file), each part sorted by
// name without case. Hidden entries (a leading '.') are left out. A folder that cannot be
// read gives no entries and `error` says why.
struct FolderListing {
    std::vector<FolderEntry> entries;
    std::string error;
};
FolderListing listFolder(const std::filesystem::path& folder, const std::vector<std::string>& extensions);

// A path typed in a dialog: "~/..." is in the home folder, an absolute path is itself, a
// relative one is relative to `base`. The result is lexically normal ("a/../b" is "b").
std::filesystem::path resolveTyped(const std::filesystem::path& base, const std::string& typed);

// `path` as a dialog's field shows it: relative to `base` when it lies inside it ("look.json",
// "sub/look.json"), else absolute.
std::string pathForField(const std::filesystem::path& path, const std::filesystem::path& base);

// The folder a file dialog opens in: the style file's folder (absolute); for an untitled
// document `fallback` (the folder last used in a dialog), else the working directory.
std::filesystem::path dialogFolder(const std::filesystem::path& stylePath, const std::filesystem::path& fallback = {});

// The model of one file dialog: the folder shown (always absolute), its listing, going into
// a sub-folder or up, and the name typed in its field.
class FileBrowser {
public:
    FileBrowser() = default;
    FileBrowser(const std::filesystem::path& folder, std::vector<std::string> extensions);

    const std::filesystem::path& folder() const { return folder_; }
    const std::vector<FolderEntry>& entries() const { return listing_.entries; }
    const std::string& error() const { return listing_.error; }

    // Shows another folder (relative: to the one shown); a folder that does not exist
    // keeps the one shown and sets error().
    void setFolder(const std::filesystem::path& folder);
    void up();                            // the parent folder
    void enter(const std::string& name);  // a sub-folder of the one shown
    void refresh();                       // lists the folder again

    // The path that a name typed in the field means (resolveTyped against folder()).
    std::filesystem::path resolve(const std::string& typed) const;

private:
    std::filesystem::path folder_;
    std::vector<std::string> extensions_;
    FolderListing listing_;
};

}  // namespace primshade::editor
