// PFM (portable float map) reading and writing.
//
// Format: "PF" (3 channels) or "Pf" (1 channel), whitespace, width, whitespace, height,
// whitespace, scale, exactly one whitespace byte, then width * height * channels 32-bit
// floats, rows from the bottom of the image to the top, little endian when scale < 0, big
// endian when scale > 0. The magnitude of the scale is ignored (no reader applies it).
//
// Speed: the pixel data is read and written with pread/pwrite in row blocks from a
// tbb::parallel_for, so the kernel copies, the row flip and the byte swap all run in
// parallel, each block through a small cache-resident buffer. No whole-file copy exists.
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "primshade/core/error.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/image/image.hpp"
#include "primshade/image/row_writer.hpp"
#include "src/image/detail.hpp"
#include "src/image/pfm_rows.hpp"

namespace primshade::image {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kHeaderProbeBytes = 256;  // a valid header is far shorter
constexpr int kRowsPerBlock = 16;               // 1920 x 3 floats: 368 KiB a block

// Owns a file descriptor.
class FileDescriptor {
public:
    explicit FileDescriptor(int fd) : fd_(fd) {}
    FileDescriptor(const FileDescriptor&) = delete;
    FileDescriptor& operator=(const FileDescriptor&) = delete;
    ~FileDescriptor() {
        if (fd_ >= 0) {
            ::close(fd_);
        }
    }
    int get() const { return fd_; }
    int release() {
        const int fd = fd_;
        fd_ = -1;
        return fd;
    }
    // Closes now, reporting failure (delayed write errors show up here).
    bool close() {
        const int fd = fd_;
        fd_ = -1;
        return ::close(fd) == 0;
    }

private:
    int fd_;
};

struct PfmHeader {
    int width = 0;
    int height = 0;
    int channels = 0;
    bool littleEndian = true;
    std::size_t dataOffset = 0;  // bytes
    std::size_t rowBytes() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(channels) * 4; }
    std::size_t dataBytes() const { return rowBytes() * static_cast<std::size_t>(height); }
};

std::string errnoText() { return std::strerror(errno); }

// Reads exactly `size` bytes at `offset` unless the file ends first; returns the count.
std::size_t preadFull(int fd, char* out, std::size_t size, std::uint64_t offset, const fs::path& path) {
    std::size_t done = 0;
    while (done < size) {
        const ssize_t n = ::pread(fd, out + done, size - done, static_cast<off_t>(offset + done));
        if (n < 0) {
            if (errno == EINTR) {
                continue;
            }
            throw Error(path.string() + ": read error: " + errnoText());
        }
        if (n == 0) {
            break;
        }
        done += static_cast<std::size_t>(n);
    }
    return done;
}

void pwriteFull(int fd, const char* data, std::size_t size, std::uint64_t offset, const fs::path& path) {
    std::size_t done = 0;
    while (done < size) {
        const ssize_t n = ::pwrite(fd, data + done, size - done, static_cast<off_t>(offset + done));
        if (n < 0) {
            if (errno == EINTR) {
                continue;
            }
            throw Error(path.string() + ": write error: " + errnoText());
        }
        done += static_cast<std::size_t>(n);
    }
}

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

// Parses the header from the first bytes of the file and checks it against the limits and
// the file size. Throws Error naming the file.
PfmHeader parseHeader(const char* buf, std::size_t n, std::uint64_t fileSize, const fs::path& path) {
    const std::string name = path.string();
    if (fileSize == 0) {
        throw Error(name + ": empty file, expected a PFM image");
    }
    if (n < 2 || buf[0] != 'P' || (buf[1] != 'F' && buf[1] != 'f')) {
        throw Error(name + ": not a PFM file (it does not start with \"PF\" or \"Pf\")");
    }
    PfmHeader h;
    h.channels = buf[1] == 'F' ? 3 : 1;
    std::size_t pos = 2;
    const auto incomplete = [&]() {
        return Error(name + ": PFM header is incomplete (expected \"" + std::string(buf, 2) +
                     " <width> <height> <scale>\" and one whitespace byte)");
    };
    const auto skipSpace = [&]() {
        if (pos >= n) {
            throw incomplete();
        }
        if (!isSpace(buf[pos])) {
            throw Error(name + ": PFM header: unexpected byte 0x" +
                        std::to_string(static_cast<unsigned char>(buf[pos])) + " at offset " + std::to_string(pos));
        }
        while (pos < n && isSpace(buf[pos])) {
            ++pos;
        }
    };
    const auto token = [&]() {
        const std::size_t start = pos;
        while (pos < n && !isSpace(buf[pos])) {
            ++pos;
        }
        if (pos >= n) {
            throw incomplete();
        }
        return std::string(buf + start, pos - start);
    };
    const auto parseSize = [&](const char* what) {
        const std::string t = token();
        std::int64_t v = 0;
        if (t.empty() || t.size() > 12 ||
            !std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; })) {
            throw Error(name + ": PFM header: " + what + " \"" + t.substr(0, 32) +
                        "\" is not a whole number (or too large)");
        }
        for (char c : t) {
            v = v * 10 + (c - '0');
        }
        return v;
    };
    skipSpace();
    const std::int64_t w = parseSize("width");
    skipSpace();
    const std::int64_t hh = parseSize("height");
    skipSpace();
    const std::string scaleText = token();
    double scale = 0.0;
    const auto [end, ec] = std::from_chars(scaleText.data(), scaleText.data() + scaleText.size(), scale);
    if (ec != std::errc() || end != scaleText.data() + scaleText.size()) {
        throw Error(name + ": PFM header: scale \"" + scaleText.substr(0, 32) + "\" is not a number");
    }
    if (!std::isfinite(scale) || scale == 0.0) {
        throw Error(name + ": PFM header: scale " + scaleText.substr(0, 32) +
                    " gives no byte order (negative: little endian, positive: big endian)");
    }
    h.littleEndian = scale < 0.0;
    // pos is at the single whitespace byte that ends the header (token() stopped at it).
    h.dataOffset = pos + 1;

    const std::string size = std::to_string(w) + "x" + std::to_string(hh);
    if (w <= 0 || hh <= 0) {
        throw Error(name + ": PFM image size " + size + " is empty");
    }
    if (w > limits::kMaxImageSide || hh > limits::kMaxImageSide) {
        throw Error(name + ": PFM image is " + size + " pixels, more than the limit of " +
                    std::to_string(limits::kMaxImageSide) + " a side (docs/LIMITS.md)");
    }
    if (w * hh > limits::kMaxImagePixels) {
        throw Error(name + ": PFM image is " + size + " = " + std::to_string(w * hh) +
                    " pixels, more than the limit of " + std::to_string(limits::kMaxImagePixels) + " (docs/LIMITS.md)");
    }
    h.width = static_cast<int>(w);
    h.height = static_cast<int>(hh);
    const std::uint64_t remaining = fileSize > h.dataOffset ? fileSize - h.dataOffset : 0;
    if (remaining < h.dataBytes()) {
        throw Error(name + ": truncated: header claims " + size + "x" + std::to_string(h.channels) + " floats (" +
                    std::to_string(h.dataBytes()) + " bytes), file holds " + std::to_string(remaining) +
                    " after the header");
    }
    // Extra bytes after the data are accepted and ignored.
    return h;
}

float loadFloat(const char* p, bool swap) {
    std::uint32_t u;
    std::memcpy(&u, p, 4);
    if (swap) {
        u = __builtin_bswap32(u);
    }
    return std::bit_cast<float>(u);
}

}  // namespace

namespace detail {

// Allocates `v` as `n` zeros, asking Linux for transparent huge pages first: on this kind
// of VM faulting in 4 KiB pages dominates reading a 1080p G-buffer (~50 ms for 91 MB, ~20
// ms with 2 MiB pages). Only a hint; without THP it is a plain resize.
void allocatePlane(std::vector<float>& v, std::size_t n) {
    reservePlane(v, n);
    v.resize(n);
}

void reservePlane(std::vector<float>& v, std::size_t n) {
    v.clear();
    v.reserve(n);
#ifdef MADV_HUGEPAGE
    // The whole 2 MiB pages inside the buffer: from the first aligned address on. Pointer
    // arithmetic on the buffer, no integer-to-pointer cast.
    constexpr std::size_t kHuge = std::size_t{2} << 20;
    char* const base = reinterpret_cast<char*>(v.data());
    const std::size_t lead = (kHuge - reinterpret_cast<std::uintptr_t>(base) % kHuge) % kHuge;
    const std::size_t bytes = n * sizeof(float);
    if (bytes >= lead + kHuge) {
        ::madvise(base + lead, (bytes - lead) & ~(kHuge - 1), MADV_HUGEPAGE);
    }
#endif
}

PfmFileRows::PfmFileRows(const fs::path& path) : path_(path) {
    const std::string name = path.string();
    const int raw = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (raw < 0) {
        if (errno == ENOENT) {
            throw Error(name + ": no such file");
        }
        throw Error(name + ": cannot open: " + errnoText());
    }
    FileDescriptor fd(raw);
    struct stat st {};
    if (::fstat(fd.get(), &st) != 0) {
        throw Error(name + ": cannot stat: " + errnoText());
    }
    if (!S_ISREG(st.st_mode)) {
        throw Error(name + (S_ISDIR(st.st_mode) ? ": is a folder, expected a PFM file" : ": not a regular file"));
    }
    const auto fileSize = static_cast<std::uint64_t>(st.st_size);
    char probe[kHeaderProbeBytes];
    const std::size_t got = preadFull(fd.get(), probe, sizeof probe, 0, path);
    const PfmHeader h = parseHeader(probe, got, fileSize, path);
    width_ = h.width;
    height_ = h.height;
    channels_ = h.channels;
    swap_ = h.littleEndian != (std::endian::native == std::endian::little);
    dataOffset_ = h.dataOffset;
    fd_ = fd.release();
}

PfmFileRows::~PfmFileRows() {
    if (fd_ >= 0) {
        ::close(fd_);
    }
}

// Calls rowFn(memoryRow, fileRowBytes) for every image row in [top, top + count), in
// parallel, with memoryRow 0 = the top of the image = the last row in the file.
template <class RowFn>
void PfmFileRows::forRows(int top, int count, RowFn rowFn) const {
    const std::string name = path_.string();
    if (top < 0 || count < 0 || top + count > height_) {
        throw Error(name + ": rows " + std::to_string(top) + " to " + std::to_string(top + count) +
                    " are outside the image's " + std::to_string(height_));
    }
    const std::size_t rowBytes = static_cast<std::size_t>(width_) * static_cast<std::size_t>(channels_) * 4;
    tbb::enumerable_thread_specific<std::vector<char>> buffers;
    tbb::parallel_for(tbb::blocked_range<int>(top, top + count, kRowsPerBlock), [&](const tbb::blocked_range<int>& r) {
        // Memory rows [y0, y1) are file rows [height - y1, height - y0), contiguous.
        const int y0 = r.begin();
        const int y1 = r.end();
        std::vector<char>& buf = buffers.local();
        const std::size_t bytes = rowBytes * static_cast<std::size_t>(y1 - y0);
        if (buf.size() < bytes) {
            buf.resize(bytes);
        }
        const std::uint64_t offset = dataOffset_ + rowBytes * static_cast<std::uint64_t>(height_ - y1);
        if (preadFull(fd_, buf.data(), bytes, offset, path_) != bytes) {
            throw Error(name + ": truncated while reading (the file changed?)");
        }
        for (int y = y0; y < y1; ++y) {
            rowFn(y, buf.data() + rowBytes * static_cast<std::size_t>(y1 - 1 - y));
        }
    });
}

void PfmFileRows::readPlanar(int top, int count, const std::array<float*, 3>& planes) const {
    const std::size_t w = static_cast<std::size_t>(width_);
    const bool swap = swap_;
    forRows(top, count, [&](int y, const char* src) {
        const std::size_t base = static_cast<std::size_t>(y - top) * w;
        if (channels_ == 1) {
            float* dst = planes[0] + base;
            if (!swap) {
                std::memcpy(dst, src, w * 4);
            } else {
                for (std::size_t x = 0; x < w; ++x) {
                    dst[x] = loadFloat(src + 4 * x, true);
                }
            }
            return;
        }
        float* d0 = planes[0] + base;
        float* d1 = planes[1] + base;
        float* d2 = planes[2] + base;
        if (!swap) {
            for (std::size_t x = 0; x < w; ++x) {
                d0[x] = loadFloat(src + 12 * x, false);
                d1[x] = loadFloat(src + 12 * x + 4, false);
                d2[x] = loadFloat(src + 12 * x + 8, false);
            }
        } else {
            for (std::size_t x = 0; x < w; ++x) {
                d0[x] = loadFloat(src + 12 * x, true);
                d1[x] = loadFloat(src + 12 * x + 4, true);
                d2[x] = loadFloat(src + 12 * x + 8, true);
            }
        }
    });
}

void PfmFileRows::readInterleaved(int top, int count, float* out) const {
    const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(channels_);
    const bool swap = swap_;
    forRows(top, count, [&](int y, const char* src) {
        float* dst = out + static_cast<std::size_t>(y - top) * n;
        if (!swap) {
            std::memcpy(dst, src, n * 4);
        } else {
            for (std::size_t i = 0; i < n; ++i) {
                dst[i] = loadFloat(src + 4 * i, true);
            }
        }
    });
}

}  // namespace detail

ImageF readPfm(const fs::path& path) {
    const detail::PfmFileRows file(path);
    ImageF img;
    img.width = file.width();
    img.height = file.height();
    img.channels = file.channels();
    detail::allocatePlane(img.data, static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) *
                                        static_cast<std::size_t>(img.channels));
    file.readInterleaved(0, img.height, img.data.data());
    return img;
}

PlanarImageF readPfmPlanar(const fs::path& path) {
    const detail::PfmFileRows file(path);
    PlanarImageF img;
    img.width = file.width();
    img.height = file.height();
    img.planes.resize(static_cast<std::size_t>(file.channels()));
    std::array<float*, 3> planes{};
    for (std::size_t c = 0; c < img.planes.size(); ++c) {
        detail::allocatePlane(img.planes[c],
                              static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height));
        planes[c] = img.planes[c].data();
    }
    file.readPlanar(0, img.height, planes);
    return img;
}

namespace {

std::string pfmHeader(int width, int height, int channels) {
    return std::string(channels == 3 ? "PF" : "Pf") + "\n" + std::to_string(width) + " " + std::to_string(height) +
           "\n-1\n";
}

// Writes image rows [y0, y0 + count) of a PFM of `height` rows, taken from rows
// [first, first + count) of `src`, at their place in the file (rows bottom to top), in
// parallel row blocks.
void pwriteRows(int fd, std::size_t dataOffset, const ImageF& src, int first, int count, int y0, int height,
                const fs::path& path) {
    const std::size_t rowFloats = static_cast<std::size_t>(src.width) * static_cast<std::size_t>(src.channels);
    const std::size_t rowBytes = rowFloats * 4;
    const int fileBegin = height - y0 - count;  // file rows [fileBegin, fileBegin + count)
    tbb::enumerable_thread_specific<std::vector<char>> buffers;
    tbb::parallel_for(tbb::blocked_range<int>(0, count, kRowsPerBlock), [&](const tbb::blocked_range<int>& r) {
        // File rows [f0, f1) hold image rows height-1-f0 down to height-f1.
        const int f0 = fileBegin + r.begin();
        const int f1 = fileBegin + r.end();
        std::vector<char>& buf = buffers.local();
        const std::size_t bytes = rowBytes * static_cast<std::size_t>(f1 - f0);
        if (buf.size() < bytes) {
            buf.resize(bytes);
        }
        for (int f = f0; f < f1; ++f) {
            const float* rowData = src.row(first + (height - 1 - f - y0));
            char* dst = buf.data() + rowBytes * static_cast<std::size_t>(f - f0);
            if constexpr (std::endian::native == std::endian::little) {
                std::memcpy(dst, rowData, rowBytes);
            } else {
                for (std::size_t i = 0; i < rowFloats; ++i) {
                    const std::uint32_t u = __builtin_bswap32(std::bit_cast<std::uint32_t>(rowData[i]));
                    std::memcpy(dst + 4 * i, &u, 4);
                }
            }
        }
        pwriteFull(fd, buf.data(), bytes, dataOffset + rowBytes * static_cast<std::uint64_t>(f0), path);
    });
}

class PfmRowWriter final : public RowWriter {
public:
    PfmRowWriter(const fs::path& path, int width, int height, int channels)
        : path_(path), width_(width), height_(height), channels_(channels) {
        const std::string name = path.string();
        if (channels != 1 && channels != 3) {
            throw Error(name + ": PFM output holds 1 or 3 channels, not " + std::to_string(channels));
        }
        if (width <= 0 || height <= 0) {
            throw Error(name + ": cannot write an empty " + std::to_string(width) + "x" + std::to_string(height) +
                        " image");
        }
        const std::string header = pfmHeader(width, height, channels);
        fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
        if (fd_ < 0) {
            throw Error(name + ": cannot write: " + errnoText());
        }
        try {
            pwriteFull(fd_, header.data(), header.size(), 0, path);
        } catch (...) {
            ::close(fd_);  // no destructor runs for a constructor that throws
            throw;
        }
        dataOffset_ = header.size();
    }
    ~PfmRowWriter() override {
        if (fd_ >= 0) {
            ::close(fd_);
        }
    }
    PfmRowWriter(const PfmRowWriter&) = delete;
    PfmRowWriter& operator=(const PfmRowWriter&) = delete;

    void write(const ImageF& band, int first, int count) override {
        const std::string name = path_.string();
        if (band.width != width_ || band.channels != channels_ || first < 0 || count < 0 ||
            first + count > band.height || next_ + count > height_ || fd_ < 0) {
            throw Error(name + ": rows that do not fit the " + std::to_string(width_) + "x" + std::to_string(height_) +
                        " PFM image");
        }
        pwriteRows(fd_, dataOffset_, band, first, count, next_, height_, path_);
        next_ += count;
    }

    void finish() override {
        const std::string name = path_.string();
        if (next_ != height_) {
            throw Error(name + ": " + std::to_string(next_) + " of " + std::to_string(height_) + " rows written");
        }
        const int fd = fd_;
        fd_ = -1;
        if (::close(fd) != 0) {
            throw Error(name + ": write error: " + errnoText());
        }
    }

private:
    fs::path path_;
    int width_, height_, channels_;
    int fd_ = -1;
    std::size_t dataOffset_ = 0;
    int next_ = 0;  // the next image row
};

}  // namespace

void writePfm(const fs::path& path, const ImageF& image) {
    const std::string name = path.string();
    detail::checkWritable(image, name, "PFM", {1, 3});
    const std::string header = pfmHeader(image.width, image.height, image.channels);
    const int raw = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (raw < 0) {
        throw Error(name + ": cannot write: " + errnoText());
    }
    FileDescriptor fd(raw);
    try {
        pwriteFull(fd.get(), header.data(), header.size(), 0, path);
        pwriteRows(fd.get(), header.size(), image, 0, image.height, 0, image.height, path);
        if (!fd.close()) {
            throw Error(name + ": write error: " + errnoText());
        }
    } catch (...) {
        std::error_code ec;
        fs::remove(path, ec);  // never leave a half-written file
        throw;
    }
}

std::unique_ptr<RowWriter> openPfmRows(const fs::path& path, int width, int height, int channels) {
    return std::make_unique<PfmRowWriter>(path, width, height, channels);
}

}  // namespace primshade::image
