#include "primshade/core/file_io.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <system_error>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include "primshade/core/error.hpp"

namespace primshade {

namespace fs = std::filesystem;

std::string readFileLimited(const fs::path& path, std::size_t maxBytes) {
    std::error_code ec;
    const auto status = fs::status(path, ec);
    if (ec || !fs::exists(status)) {
        throw Error(path.string() + ": no such file");
    }
    if (fs::is_directory(status)) {
        throw Error(path.string() + ": is a folder, expected a file");
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw Error(path.string() + ": cannot open: " + std::strerror(errno));
    }
    in.seekg(0, std::ios::end);
    const auto size = static_cast<std::streamoff>(in.tellg());
    if (size < 0) {
        throw Error(path.string() + ": cannot determine the file size");
    }
    if (static_cast<std::uintmax_t>(size) > maxBytes) {
        throw Error(path.string() + ": file is " + std::to_string(size) + " bytes, more than the limit of " +
                    std::to_string(maxBytes));
    }
    in.seekg(0, std::ios::beg);
    std::string bytes(static_cast<std::size_t>(size), '\0');
    if (size > 0 && !in.read(bytes.data(), size)) {
        throw Error(path.string() + ": read error");
    }
    return bytes;
}

fs::path temporaryPathFor(const fs::path& finalPath) {
    static std::atomic<unsigned> counter{0};
    const fs::path parent = finalPath.has_parent_path() ? finalPath.parent_path() : fs::path(".");
    std::string name = ".";
    name += finalPath.filename().string();
    name += ".primshade-";
    name += std::to_string(::getpid());
    name += '-';
    name += std::to_string(counter.fetch_add(1));
    name += ".tmp";
    return parent / name;
}

std::string finalNameOfTemporary(std::string_view fileName) {
    constexpr std::string_view kMark = ".primshade-", kSuffix = ".tmp";
    if (fileName.size() < 2 + kMark.size() + kSuffix.size() || fileName.front() != '.' ||
        fileName.substr(fileName.size() - kSuffix.size()) != kSuffix) {
        return {};
    }
    const std::size_t mark = fileName.rfind(kMark);
    if (mark == std::string_view::npos || mark < 2) {
        return {};
    }
    // PID-N between the mark and the suffix.
    const std::string_view id =
        fileName.substr(mark + kMark.size(), fileName.size() - kSuffix.size() - mark - kMark.size());
    const std::size_t dash = id.find('-');
    const auto digits = [](std::string_view s) {
        return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
    };
    if (dash == std::string_view::npos || !digits(id.substr(0, dash)) || !digits(id.substr(dash + 1))) {
        return {};
    }
    return std::string(fileName.substr(1, mark - 1));
}

void writeFileAtomic(const fs::path& path, std::string_view bytes) {
    OutputSet set;
    set.write(path, [&](const fs::path& tmp) {
        std::FILE* f = std::fopen(tmp.c_str(), "wb");
        if (f == nullptr) {
            throw Error(path.string() + ": cannot write: " + std::strerror(errno));
        }
        const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
        const bool closed = std::fclose(f) == 0;
        if (!ok || !closed) {
            throw Error(path.string() + ": write error: " + std::strerror(errno));
        }
    });
    set.commit();
}

bool userMayWrite(const fs::path& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
        return true;  // missing (or unreadable: the rename reports it)
    }
    const mode_t mode = st.st_mode;
    const uid_t uid = ::geteuid();
    if (uid == 0) {
        return (mode & (S_IWUSR | S_IWGRP | S_IWOTH)) != 0;
    }
    if (st.st_uid == uid) {
        return (mode & S_IWUSR) != 0;
    }
    bool inGroup = st.st_gid == ::getegid();
    if (!inGroup) {
        const int n = ::getgroups(0, nullptr);
        std::vector<gid_t> groups(static_cast<std::size_t>(std::max(n, 0)));
        const int got = n > 0 ? ::getgroups(n, groups.data()) : 0;
        for (int i = 0; i < got && !inGroup; ++i) {
            inGroup = groups[static_cast<std::size_t>(i)] == st.st_gid;
        }
    }
    return (mode & (inGroup ? S_IWGRP : S_IWOTH)) != 0;
}

fs::path resolveOutputPath(const fs::path& path) {
    fs::path p = path;
    std::error_code ec;
    for (int hops = 0; hops < 40 && fs::is_symlink(fs::symlink_status(p, ec)); ++hops) {
        const fs::path target = fs::read_symlink(p, ec);
        if (ec) {
            break;
        }
        p = target.is_absolute() ? target : (p.has_parent_path() ? p.parent_path() : fs::path(".")) / target;
    }
    return p;
}

OutputSet::~OutputSet() {
    if (committed_) {
        return;
    }
    for (const auto& e : entries_) {
        std::error_code ec;
        fs::remove(e.temporary, ec);
    }
    for (auto it = createdFolders_.rbegin(); it != createdFolders_.rend(); ++it) {
        std::error_code ec;
        fs::remove(*it, ec);  // only when empty
    }
}

fs::path OutputSet::add(const fs::path& finalPath, bool createParent) {
    std::error_code ec;
    const fs::path target = resolveOutputPath(finalPath);
    if (fs::is_directory(target, ec)) {
        throw Error(finalPath.string() + ": is a folder, expected a file name");
    }
    if (!userMayWrite(target)) {
        throw Error(finalPath.string() + ": the file is read-only (no write permission); not replaced");
    }
    const fs::path canonicalTarget = fs::weakly_canonical(target, ec);
    for (const Entry& e : entries_) {
        std::error_code ec2;
        if (fs::weakly_canonical(e.final, ec2) == canonicalTarget && !ec && !ec2) {
            throw Error(finalPath.string() + ": named twice as an output (also as " + e.shown.string() + ")");
        }
    }
    const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
    if (createParent && !fs::exists(parent, ec)) {
        // The missing folders, outermost first, to remove again if the set is not committed.
        std::vector<fs::path> missing;
        for (fs::path p = parent; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
            missing.push_back(p);
            if (p == p.parent_path()) {
                break;
            }
        }
        fs::create_directories(parent, ec);
        if (ec) {
            throw Error(finalPath.parent_path().string() + ": cannot create folder: " + ec.message());
        }
        createdFolders_.insert(createdFolders_.end(), missing.rbegin(), missing.rend());
    }
    if (!fs::is_directory(parent, ec)) {
        throw Error(finalPath.string() + ": folder " + parent.string() + " does not exist");
    }
    entries_.push_back({temporaryPathFor(target), target, finalPath});
    return entries_.back().temporary;
}

void OutputSet::write(const fs::path& finalPath, const std::function<void(const fs::path&)>& writer,
                      bool createParent) {
    const fs::path tmp = add(finalPath, createParent);
    try {
        writer(tmp);
    } catch (const StyleError&) {
        throw;
    } catch (const Error& e) {
        std::string message = e.what();
        const std::string from = tmp.string(), to = finalPath.string();
        for (std::size_t at = message.find(from); at != std::string::npos; at = message.find(from, at + to.size())) {
            message.replace(at, from.size(), to);
        }
        throw Error(message);
    }
}

void OutputSet::commit() {
    for (const auto& e : entries_) {
        // Replacing a file keeps its permission bits and owner (chown needs privilege;
        // where it is refused the new file keeps this process's owner).
        struct stat st {};
        if (::stat(e.final.c_str(), &st) == 0 && S_ISREG(st.st_mode)) {
            (void)::chmod(e.temporary.c_str(), st.st_mode & 07777);
            if (::chown(e.temporary.c_str(), st.st_uid, st.st_gid) != 0) {
                (void)::chown(e.temporary.c_str(), static_cast<uid_t>(-1), st.st_gid);
                (void)::chmod(e.temporary.c_str(), st.st_mode & 07777);
            }
        }
        std::error_code ec;
        fs::rename(e.temporary, e.final, ec);
        if (ec) {
            throw Error(e.shown.string() + ": cannot replace: " + ec.message());
        }
    }
    committed_ = true;
}

}  // namespace primshade
