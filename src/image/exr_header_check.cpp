// OpenEXR header checks (see exr_header_check.hpp). The layout, per OpenEXR's "OpenEXR File
// Layout": magic number, version field, then one header (a multi-part file: several, ended
// by an empty one), then the chunk offset tables (one 8-byte offset a chunk), then chunks.
// A header is a list of attributes (name, type name, int32 size, `size` bytes of value)
// ended by a NUL byte. All numbers are little endian.
#include "src/image/exr_header_check.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

#include "primshade/core/error.hpp"
#include "primshade/core/limits.hpp"

namespace primshade::image::detail {
namespace {

namespace fs = std::filesystem;

constexpr std::uint32_t kMagic = 20000630;  // bytes 76 2f 31 01
constexpr std::uint32_t kVersion = 2;       // the version field's low byte
constexpr std::uint32_t kTiledFlag = 0x200;
constexpr std::uint32_t kMultiPartFlag = 0x1000;
constexpr std::uint32_t kKnownFlags = 0x200 | 0x400 | 0x800 | 0x1000;  // tiled, long names, deep, multi-part
// OpenEXR 3.1 reads every attribute, type and channel name as up to 255 bytes and a NUL,
// whether or not the long-names flag is set (without it the format allows 31 bytes, but a
// longer name does not put the reading out of step, and OpenEXR accepts it).
constexpr std::size_t kMaxNameBytes = 255;
constexpr std::size_t kMaxShownName = 64;  // bytes of a name quoted in a message
constexpr std::uint64_t kHuge = ~std::uint64_t{0};

// The attribute types whose value OpenEXR 3.1 reads as a fixed number of bytes, whatever
// the size field says.
struct FixedType {
    std::string_view name;
    std::uint32_t bytes;
};
constexpr std::array<FixedType, 24> kFixedTypes{{
    {"box2i", 16},
    {"box2f", 16},
    {"chromaticities", 32},
    {"compression", 1},
    {"deepImageState", 1},
    {"double", 8},
    {"envmap", 1},
    {"float", 4},
    {"int", 4},
    {"keycode", 28},
    {"lineOrder", 1},
    {"m33d", 72},
    {"m33f", 36},
    {"m44d", 128},
    {"m44f", 64},
    {"rational", 8},
    {"tiledesc", 9},
    {"timecode", 8},
    {"v2d", 16},
    {"v2f", 8},
    {"v2i", 8},
    {"v3d", 24},
    {"v3f", 12},
    {"v3i", 12},
}};

constexpr std::array<const char*, 10> kCompressionNames{"NONE",  "RLE", "ZIPS", "ZIP",  "PIZ",
                                                        "PXR24", "B44", "B44A", "DWAA", "DWAB"};

// Scanlines in one chunk of a scanline part, per compression (0 NONE ... 9 DWAB).
constexpr std::array<std::int64_t, 10> kLinesPerBlock{1, 1, 1, 16, 32, 16, 32, 32, 32, 256};

std::uint32_t u32(const std::string& b, std::size_t at) {
    const auto byte = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + i])); };
    return byte(0) | (byte(1) << 8) | (byte(2) << 16) | (byte(3) << 24);
}

std::int32_t i32(const std::string& b, std::size_t at) { return static_cast<std::int32_t>(u32(b, at)); }

// A name as it may appear in a one-line message: printable ASCII kept, other bytes as \xNN,
// cut after kMaxShownName bytes.
std::string printable(std::string_view s) {
    static constexpr char kHex[] = "0123456789abcdef";
    std::string out;
    for (const char ch : s.substr(0, kMaxShownName)) {
        const auto c = static_cast<unsigned char>(ch);
        if (c >= 0x20 && c < 0x7f && c != '"' && c != '\\') {
            out += ch;
        } else {
            out += "\\x";
            out += kHex[c >> 4];
            out += kHex[c & 15];
        }
    }
    if (s.size() > kMaxShownName) {
        out += "...";
    }
    return out;
}

std::uint64_t ceilDiv(std::uint64_t a, std::uint64_t b) { return a / b + (a % b != 0 ? 1 : 0); }

std::uint64_t addSaturated(std::uint64_t a, std::uint64_t b) { return a > kHuge - b ? kHuge : a + b; }

// OpenEXR's level sizes for MIPMAP and RIPMAP tiles (ImfTiledMisc.cpp): a level count of
// floor (round down) or ceil (round up) of log2(size), plus one; level l is size / 2^l, so
// rounded, at least 1.
int levelCount(std::int64_t size, bool roundUp) {
    int log = 0;
    bool exact = true;
    for (std::int64_t s = size; s > 1; s >>= 1) {
        exact = exact && (s & 1) == 0;
        ++log;
    }
    return log + (roundUp && !exact ? 1 : 0) + 1;
}

std::int64_t levelSize(std::int64_t size, int level, bool roundUp) {
    const std::int64_t b = std::int64_t{1} << level;
    std::int64_t s = size / b;
    if (roundUp && s * b < size) {
        ++s;
    }
    return std::max<std::int64_t>(s, 1);
}

// Tiles along one axis summed over that axis' levels (RIPMAP), or of level 0 only.
std::uint64_t tilesAlong(std::int64_t size, std::uint32_t tile, int levels, bool roundUp) {
    std::uint64_t n = 0;
    for (int l = 0; l < levels; ++l) {
        n += ceilDiv(static_cast<std::uint64_t>(levelSize(size, l, roundUp)), tile);
    }
    return n;
}

// What the checks need of one part's header.
struct Part {
    std::optional<std::array<std::int32_t, 4>> dataWindow;  // xMin yMin xMax yMax
    std::optional<unsigned> compression;
    struct Tiles {
        std::uint32_t x = 0, y = 0;
        unsigned levelMode = 0, roundingMode = 0;
    };
    std::optional<Tiles> tiles;
    std::optional<std::int32_t> chunkCount;
    std::optional<std::string> type;
};

// A forward reader over the file that knows its position and size.
class Reader {
public:
    Reader(std::istream& in, std::uintmax_t size) : in_(in), size_(size) {}
    std::uintmax_t pos() const { return pos_; }
    std::uintmax_t left() const { return size_ - pos_; }
    // False at the end of the file.
    bool byte(char& c) {
        if (pos_ >= size_ || !in_.get(c)) {
            return false;
        }
        ++pos_;
        return true;
    }
    bool bytes(std::size_t n, std::string& out) {
        if (n > left()) {
            return false;
        }
        out.assign(n, '\0');
        if (!in_.read(out.data(), static_cast<std::streamsize>(n))) {
            return false;
        }
        pos_ += n;
        return true;
    }
    bool skip(std::uintmax_t n) {
        if (n > left() || !in_.seekg(static_cast<std::streamoff>(n), std::ios::cur)) {
            return false;
        }
        pos_ += n;
        return true;
    }

private:
    std::istream& in_;
    std::uintmax_t size_;
    std::uintmax_t pos_ = 0;
};

class Walk {
public:
    Walk(std::istream& in, std::uintmax_t fileSize, const std::string& what)
        : r_(in, fileSize), fileSize_(fileSize), what_(what) {}

    void run() {
        std::string head;
        if (!r_.bytes(8, head) || u32(head, 0) != kMagic) {
            return;  // OpenEXR: "not an OpenEXR file"
        }
        const std::uint32_t version = u32(head, 4);
        if ((version & 0xff) != kVersion || (version & ~std::uint32_t{0xff} & ~kKnownFlags) != 0) {
            return;  // OpenEXR refuses the version before it reads a header
        }
        multiPart_ = (version & kMultiPartFlag) != 0;
        tiledFlag_ = (version & kTiledFlag) != 0;
        std::uint64_t chunks = 0;
        std::string chunkText;
        for (int index = 0;; ++index) {
            if (multiPart_) {
                char c = 0;
                if (!r_.byte(c)) {
                    truncated("before the empty header that ends a multi-part file's headers");
                }
                if (c == '\0') {
                    break;  // the empty header after the last one
                }
                pending_ = c;
            }
            part_ = multiPart_ ? "part " + std::to_string(index) + ": " : std::string();
            const Part part = readHeader();
            const std::uint64_t n = checkPart(part, chunkText);
            chunks = addSaturated(chunks, n);
            if (!multiPart_) {
                break;
            }
        }
        part_.clear();
        const std::uint64_t tableBytes = chunks > kHuge / 8 ? kHuge : chunks * 8;
        if (tableBytes > r_.left()) {
            fail("the chunk offset table" + std::string(multiPart_ ? "s" : "") + " of " + std::to_string(chunks) +
                 " chunks (" + chunkText + ") need" + (multiPart_ ? "" : "s") + " " + std::to_string(tableBytes) +
                 " bytes, 8 a chunk, but only " + std::to_string(r_.left()) +
                 " bytes follow the header; the file is truncated or corrupt");
        }
    }

private:
    [[noreturn]] void fail(const std::string& why) const { throw Error(what_ + ": OpenEXR header: " + part_ + why); }
    [[noreturn]] void truncated(const std::string& where) const {
        throw Error(what_ + ": OpenEXR header: " + part_ + "the file (" + std::to_string(fileSize_) + " bytes) ends " +
                    where + "; it is truncated");
    }

    static std::string quoted(std::string_view name) {
        std::string out(1, '"');  // built in place: GCC 12 warns (-Wrestrict) on "\"" + std::string
        out += printable(name);
        out += '"';
        return out;
    }

    // A NUL-terminated name of at most kMaxNameBytes bytes that must end before `end`.
    // nullopt: the file (or `end`) came first; a name of kMaxNameBytes + 1 bytes: too long.
    std::optional<std::string> readName(std::uintmax_t end) {
        std::string name;
        if (pending_) {
            name += *pending_;
            pending_.reset();
        }
        char c = 0;
        while (name.size() <= kMaxNameBytes) {
            if (r_.pos() >= end || !r_.byte(c)) {
                return std::nullopt;
            }
            if (c == '\0') {
                return name;
            }
            name += c;
        }
        return name;
    }

    std::string readName(std::uintmax_t end, const char* kind, const std::string& where) {
        std::optional<std::string> name = readName(end);
        if (!name) {
            truncated("inside " + where);
        }
        if (name->size() > kMaxNameBytes) {
            fail(std::string(kind) + " " + quoted(*name) + " is not NUL-terminated within " +
                 std::to_string(kMaxNameBytes) + " bytes");
        }
        return *name;
    }

    Part readHeader() {
        Part part;
        std::string lastName;
        for (;;) {
            const std::string after =
                lastName.empty() ? "the header" : "the header, after attribute " + quoted(lastName);
            const std::string name = readName(kHuge, "attribute name", after);
            if (name.empty()) {
                return part;
            }
            const std::string type = readName(kHuge, "attribute type name", "the type of attribute " + quoted(name));
            std::string sizeBytes;
            if (!r_.bytes(4, sizeBytes)) {
                truncated("inside the size of attribute " + quoted(name));
            }
            const std::int32_t size = i32(sizeBytes, 0);
            const std::string attr = "attribute " + quoted(name) + " (" + printable(type) + ")";
            if (size < 0) {
                fail(attr + " declares a negative size (" + std::to_string(size) + ")");
            }
            const auto bytes = static_cast<std::uint32_t>(size);
            if (bytes > r_.left()) {
                fail(attr + " declares a value of " + std::to_string(bytes) + " bytes, but only " +
                     std::to_string(r_.left()) + " bytes of the " + std::to_string(fileSize_) +
                     "-byte file are left; the file is truncated or corrupt");
            }
            readValue(part, name, type, bytes, attr);
            lastName = name;
        }
    }

    void readValue(Part& part, const std::string& name, const std::string& type, std::uint32_t size,
                   const std::string& attr) {
        const std::uintmax_t end = r_.pos() + size;
        for (const FixedType& f : kFixedTypes) {
            if (type == f.name && size != f.bytes) {
                fail(attr + " has size " + std::to_string(size) + ", but a " + std::string(f.name) + " value is " +
                     std::to_string(f.bytes) + (f.bytes == 1 ? " byte" : " bytes") +
                     " (OpenEXR would read the rest of the header out of step)");
            }
        }
        std::string v;
        const auto value = [&](std::size_t n) {
            if (!r_.bytes(n, v)) {
                truncated("inside the value of " + attr);
            }
        };
        if (name == "dataWindow" && type == "box2i") {
            value(16);
            part.dataWindow = std::array<std::int32_t, 4>{i32(v, 0), i32(v, 4), i32(v, 8), i32(v, 12)};
        } else if (name == "compression" && type == "compression") {
            value(1);
            part.compression = static_cast<unsigned char>(v[0]);
        } else if (name == "tiles" && type == "tiledesc") {
            value(9);
            const auto mode = static_cast<unsigned char>(v[8]);
            part.tiles = Part::Tiles{u32(v, 0), u32(v, 4), mode & 15u, static_cast<unsigned>(mode >> 4)};
        } else if (name == "chunkCount" && type == "int") {
            value(4);
            part.chunkCount = i32(v, 0);
        } else if (name == "type" && type == "string" && size <= 64) {
            value(size);
            part.type = v;
        } else if (type == "chlist") {
            readChannelList(end, size, attr);
        } else if (type == "preview") {
            if (size < 8) {
                fail(attr + " has size " + std::to_string(size) + ", less than the 8 bytes of its width and height");
            }
            value(8);
            const std::uint64_t pixels = std::uint64_t{u32(v, 0)} * u32(v, 4);
            if (pixels > (kHuge - 8) / 4 || 8 + 4 * pixels != size) {
                fail(attr + " declares a " + std::to_string(u32(v, 0)) + "x" + std::to_string(u32(v, 4)) +
                     " preview image, which does not fill its size of " + std::to_string(size) + " bytes");
            }
        } else if (type == "stringvector") {
            while (r_.pos() < end) {
                if (end - r_.pos() < 4) {
                    fail(attr + ": the length of a string is cut off by the attribute's size");
                }
                value(4);
                const std::int32_t length = i32(v, 0);
                if (length < 0 || static_cast<std::uintmax_t>(length) > end - r_.pos()) {
                    fail(attr + " holds a string of " + std::to_string(length) + " bytes, more than the " +
                         std::to_string(end - r_.pos()) + " bytes left of its size");
                }
                skipTo(r_.pos() + static_cast<std::uint32_t>(length), attr);
            }
        } else if (type == "idmanifest" && size < 4) {
            fail(attr + " has size " + std::to_string(size) + ", less than the 4 bytes of its uncompressed size");
        }
        skipTo(end, attr);
    }

    void skipTo(std::uintmax_t end, const std::string& attr) {
        if (!r_.skip(end - r_.pos())) {
            truncated("inside the value of " + attr);
        }
    }

    // OpenEXR 3.1 reads a channel list up to its empty name whatever its size says, so the
    // list must end exactly where the size says. Each channel: name, 16 bytes.
    void readChannelList(std::uintmax_t end, std::uint32_t size, const std::string& attr) {
        for (;;) {
            const std::optional<std::string> channel = readName(end);
            if (!channel) {
                fail(attr + ": the channel list does not end within its size of " + std::to_string(size) + " bytes");
            }
            if (channel->size() > kMaxNameBytes) {
                fail(attr + ": channel name " + quoted(*channel) + " is not NUL-terminated within " +
                     std::to_string(kMaxNameBytes) + " bytes");
            }
            if (channel->empty()) {
                if (r_.pos() != end) {
                    fail(attr + ": the channel list ends " + std::to_string(end - r_.pos()) +
                         " bytes before its declared size");
                }
                return;
            }
            if (end - r_.pos() < 16) {
                fail(attr + ": channel " + quoted(*channel) + " is cut off by the attribute's size");
            }
            skipTo(r_.pos() + 16, attr);
        }
    }

    // The limits on the part's data window; returns its chunk count (a lower bound
    // of what OpenEXR allocates offsets for) and describes it in `text`.
    std::uint64_t checkPart(const Part& part, std::string& text) {
        // OpenEXR starts from a default header: data window (0, 0)-(63, 63), ZIP.
        const std::array<std::int32_t, 4> dw = part.dataWindow.value_or(std::array<std::int32_t, 4>{0, 0, 63, 63});
        const std::int64_t w = std::int64_t{dw[2]} - dw[0] + 1;
        const std::int64_t h = std::int64_t{dw[3]} - dw[1] + 1;
        const std::string size = std::to_string(w) + "x" + std::to_string(h);
        if (w <= 0 || h <= 0) {
            fail("dataWindow (" + std::to_string(dw[0]) + ", " + std::to_string(dw[1]) + ")-(" + std::to_string(dw[2]) +
                 ", " + std::to_string(dw[3]) + ") is empty");
        }
        if (w > limits::kMaxImageSide || h > limits::kMaxImageSide) {
            fail("dataWindow is " + size + " pixels, more than the limit of " + std::to_string(limits::kMaxImageSide) +
                 " a side (docs/LIMITS.md)");
        }
        if (w * h > limits::kMaxImagePixels) {
            fail("dataWindow is " + size + " = " + std::to_string(w * h) + " pixels, more than the limit of " +
                 std::to_string(limits::kMaxImagePixels) + " (docs/LIMITS.md)");
        }
        const bool knownType = !part.type || *part.type == "scanlineimage" || *part.type == "tiledimage" ||
                               *part.type == "deepscanline" || *part.type == "deeptile";
        const bool tiled =
            multiPart_ ? part.type && (*part.type == "tiledimage" || *part.type == "deeptile") : tiledFlag_;
        std::uint64_t computed = 0;
        std::string how;
        if (knownType && tiled && part.tiles && part.tiles->x > 0 && part.tiles->y > 0 && part.tiles->levelMode < 3) {
            const Part::Tiles& t = *part.tiles;
            const std::string tileSize = std::to_string(t.x) + "x" + std::to_string(t.y);
            const bool up = t.roundingMode == 1;
            if (t.levelMode == 0) {  // ONE_LEVEL
                computed = tilesAlong(w, t.x, 1, up) * tilesAlong(h, t.y, 1, up);
            } else if (t.levelMode == 1) {  // MIPMAP: levels of both axes together
                const int levels = levelCount(std::max(w, h), up);
                for (int l = 0; l < levels; ++l) {
                    computed += ceilDiv(static_cast<std::uint64_t>(levelSize(w, l, up)), t.x) *
                                ceilDiv(static_cast<std::uint64_t>(levelSize(h, l, up)), t.y);
                }
            } else {  // RIPMAP: every pair of x and y levels
                computed = tilesAlong(w, t.x, levelCount(w, up), up) * tilesAlong(h, t.y, levelCount(h, up), up);
            }
            static constexpr std::array<const char*, 3> kModes{"", " over all mipmap levels",
                                                               " over all ripmap levels"};
            how = std::to_string(computed) + " tiles of " + tileSize + kModes[t.levelMode] + " for " + size;
        } else if (knownType && !tiled && part.compression.value_or(3) < kLinesPerBlock.size()) {
            const unsigned c = part.compression.value_or(3);  // ZIP when absent
            const std::int64_t lines = kLinesPerBlock[c];
            computed = ceilDiv(static_cast<std::uint64_t>(h), static_cast<std::uint64_t>(lines));
            how = std::to_string(computed) + (computed == 1 ? " block of " : " blocks of ") + std::to_string(lines) +
                  (lines == 1 ? " scanline" : " scanlines") + " (compression " + kCompressionNames[c] + ") for " + size;
        }
        std::uint64_t chunks = computed;
        if (multiPart_ && part.chunkCount) {
            if (*part.chunkCount < 0) {
                fail("chunkCount is negative (" + std::to_string(*part.chunkCount) + ")");
            }
            const auto declared = static_cast<std::uint64_t>(*part.chunkCount);
            if (declared > computed) {
                chunks = declared;
                how = "chunkCount " + std::to_string(declared);
            }
        }
        if (!how.empty()) {
            text += (text.empty() ? "" : ", ") + part_ + how;
        }
        return chunks;
    }

    Reader r_;
    std::uintmax_t fileSize_;
    const std::string& what_;
    bool multiPart_ = false;
    bool tiledFlag_ = false;
    std::string part_;             // "part 2: " in a multi-part file's messages
    std::optional<char> pending_;  // a name's first byte, read to look for the end of the headers
};

}  // namespace

void checkExrHeader(const fs::path& path, const std::string& what) {
    std::error_code ec;
    const std::uintmax_t fileSize = fs::file_size(path, ec);
    if (ec) {
        return;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        return;
    }
    Walk(in, fileSize, what).run();
}

}  // namespace primshade::image::detail
