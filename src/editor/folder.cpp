// The editor's file dialogs without a window (include/primshade/editor/folder.hpp).
#include "primshade/editor/folder.hpp"

#include <algorithm>
#include <cstdlib>
#include <system_error>

#include "primshade/core/text.hpp"

namespace primshade::editor {

namespace fs = std::filesystem;

namespace {

bool byName(const FolderEntry& a, const FolderEntry& b) {
    const std::string la = toLower(a.name), lb = toLower(b.name);
    return la != lb ? la < lb : a.name < b.name;
}

}  // namespace

FolderListing listFolder(const fs::path& folder, const std::vector<std::string>& extensions) {
    FolderListing out;
    std::error_code ec;
    fs::directory_iterator it(folder, fs::directory_options::skip_permission_denied, ec);
    if (ec) {
        out.error = folder.string() + ": " + ec.message();
        return out;
    }
    std::vector<std::string> exts;
    exts.reserve(extensions.size());
    for (const std::string& e : extensions) {
        exts.push_back(toLower(e));
    }
    std::vector<FolderEntry> folders, files;
    for (const fs::directory_entry& entry : it) {
        const std::string name = entry.path().filename().string();
        if (name.empty() || name[0] == '.') {
            continue;
        }
        std::error_code typeError;
        if (entry.is_directory(typeError)) {
            folders.push_back({name, true});
        } else if (entry.is_regular_file(typeError)) {
            const std::string ext = toLower(entry.path().extension().string());
            if (exts.empty() || std::find(exts.begin(), exts.end(), ext) != exts.end()) {
                files.push_back({name, false});
            }
        }
    }
    std::sort(folders.begin(), folders.end(), byName);
    std::sort(files.begin(), files.end(), byName);
    out.entries = std::move(folders);
    out.entries.insert(out.entries.end(), files.begin(), files.end());
    return out;
}

fs::path resolveTyped(const fs::path& base, const std::string& typed) {
    if (typed == "~" || typed.rfind("~/", 0) == 0) {
        if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
            return (fs::path(home) / typed.substr(std::min<std::size_t>(typed.size(), 2))).lexically_normal();
        }
    }
    const fs::path p(typed);
    return (p.is_absolute() ? p : base / p).lexically_normal();
}

std::string pathForField(const fs::path& path, const fs::path& base) {
    if (path.empty()) {
        return {};
    }
    std::error_code ec;
    const fs::path abs = fs::absolute(path, ec).lexically_normal();
    const fs::path rel = abs.lexically_relative(base.lexically_normal());
    if (!rel.empty() && *rel.begin() != "..") {
        return rel.string();
    }
    return abs.string();
}

fs::path dialogFolder(const fs::path& stylePath, const fs::path& fallback) {
    std::error_code ec;
    const fs::path chosen = !stylePath.empty() ? stylePath.parent_path() : fallback;
    fs::path abs = fs::absolute(chosen.empty() ? fs::path(".") : chosen, ec).lexically_normal();
    if (ec) {
        return fs::current_path(ec);
    }
    if (abs.has_relative_path() && !abs.has_filename()) {
        abs = abs.parent_path();
    }
    return abs;
}

FileBrowser::FileBrowser(const fs::path& folder, std::vector<std::string> extensions)
    : extensions_(std::move(extensions)) {
    std::error_code ec;
    folder_ = fs::absolute(folder.empty() ? fs::path(".") : folder, ec).lexically_normal();
    if (folder_.has_relative_path() && !folder_.has_filename()) {
        folder_ = folder_.parent_path();  // "/a/b/" is "/a/b"
    }
    refresh();
}

void FileBrowser::setFolder(const fs::path& folder) {
    fs::path next = folder.is_absolute() ? folder.lexically_normal() : (folder_ / folder).lexically_normal();
    if (next.has_relative_path() && !next.has_filename()) {
        next = next.parent_path();
    }
    std::error_code ec;
    if (!fs::is_directory(next, ec)) {
        listing_.error = next.string() + ": not a folder";
        return;
    }
    folder_ = next;
    refresh();
}

void FileBrowser::up() {
    if (folder_.has_parent_path() && folder_.parent_path() != folder_) {
        setFolder(folder_.parent_path());
    }
}

void FileBrowser::enter(const std::string& name) { setFolder(folder_ / name); }

void FileBrowser::refresh() { listing_ = listFolder(folder_, extensions_); }

fs::path FileBrowser::resolve(const std::string& typed) const { return resolveTyped(folder_, typed); }

}  // namespace primshade::editor
