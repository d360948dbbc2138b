#include "primshade/core/file_io.hpp"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <system_error>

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

void writeFileAtomic(const fs::path& path, std::string_view bytes) {
    OutputSet set;
    const fs::path tmp = set.add(path);
    {
        std::FILE* f = std::fopen(tmp.c_str(), "wb");
        if (f == nullptr) {
            throw Error(path.string() + ": cannot write: " + std::strerror(errno));
        }
        const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
        const bool closed = std::fclose(f) == 0;
        if (!ok || !closed) {
            throw Error(path.string() + ": write error: " + std::strerror(errno));
        }
    }
    set.commit();
}

OutputSet::~OutputSet() {
    if (committed_) {
        return;
    }
    for (const auto& e : entries_) {
        std::error_code ec;
        fs::remove(e.temporary, ec);
    }
}

fs::path OutputSet::add(const fs::path& finalPath, bool createParent) {
    std::error_code ec;
    if (fs::is_directory(finalPath, ec)) {
        throw Error(finalPath.string() + ": is a folder, expected a file name");
    }
    if (createParent && finalPath.has_parent_path()) {
        fs::create_directories(finalPath.parent_path(), ec);
        if (ec) {
            throw Error(finalPath.parent_path().string() + ": cannot create folder: " + ec.message());
        }
    }
    const fs::path parent = finalPath.has_parent_path() ? finalPath.parent_path() : fs::path(".");
    if (!fs::is_directory(parent, ec)) {
        throw Error(finalPath.string() + ": folder " + parent.string() + " does not exist");
    }
    entries_.push_back({temporaryPathFor(finalPath), finalPath});
    return entries_.back().temporary;
}

void OutputSet::commit() {
    for (const auto& e : entries_) {
        std::error_code ec;
        fs::rename(e.temporary, e.final, ec);
        if (ec) {
            throw Error(e.final.string() + ": cannot replace: " + ec.message());
        }
    }
    committed_ = true;
}

}  // namespace primshade
