// Materials and textures out of Assimp (materials.hpp). Images are decoded with Debian's
// stb_image (libstb) in the importer's child process, so a malformed image cannot take the
// caller down either.
#include "materials.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <system_error>
#include <type_traits>

#include <stb_image.h>

#include <assimp/material.h>
#include <assimp/scene.h>

#include "primshade/core/error.hpp"
#include "primshade/core/limits.hpp"

namespace primshade::geometry::detail {

namespace {

// Decodes an encoded image (PNG, JPEG, TGA, BMP, ...) to RGBA8 within the limits, or
// returns why not.
std::string decode(const unsigned char* data, std::size_t size, MeshTexture& out) {
    if (size == 0 || size > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
        return "is empty or too large";
    }
    int w = 0, h = 0, c = 0;
    if (stbi_info_from_memory(data, static_cast<int>(size), &w, &h, &c) == 0) {
        return std::string("is not an image stb_image reads (") + stbi_failure_reason() + ")";
    }
    if (w <= 0 || h <= 0 || w > limits::kMaxTextureSide || h > limits::kMaxTextureSide ||
        std::int64_t{w} * h > limits::kMaxTexturePixels) {
        return "is " + std::to_string(w) + "x" + std::to_string(h) + " pixels, beyond the texture limits (" +
               std::to_string(limits::kMaxTextureSide) + " a side, " + std::to_string(limits::kMaxTexturePixels) +
               " pixels; docs/LIMITS.md)";
    }
    unsigned char* pixels = stbi_load_from_memory(data, static_cast<int>(size), &w, &h, &c, 4);
    if (pixels == nullptr) {
        return std::string("cannot be decoded (") + stbi_failure_reason() + ")";
    }
    out.width = w;
    out.height = h;
    out.rgba.assign(pixels, pixels + std::size_t{4} * static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    stbi_image_free(pixels);
    return {};
}

std::string readFile(const std::filesystem::path& path, std::string& bytes) {
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (ec) {
        return "cannot be read";
    }
    if (size > limits::kMaxTextureFileBytes) {
        return "is " + std::to_string(size) + " bytes, more than the limit of " +
               std::to_string(limits::kMaxTextureFileBytes) + " (docs/LIMITS.md)";
    }
    std::ifstream in(path, std::ios::binary);
    bytes.assign(static_cast<std::size_t>(size), '\0');
    if (!in || !in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()))) {
        return "cannot be read";
    }
    return {};
}

// %XX escapes of a URI (glTF's relative URIs may carry them).
std::string percentDecoded(const std::string& s) {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
            std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
            out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
            i += 2;
        } else {
            out += s[i];
        }
    }
    return out;
}

// The file an external texture reference names: relative to the model's folder (as
// written, then percent-decoded), an absolute path as it is, then its file name in the
// model's folder (files moved together with the model). Empty when none exists.
std::filesystem::path findTexture(std::string ref, const std::filesystem::path& folder) {
    std::replace(ref.begin(), ref.end(), '\\', '/');
    if (ref.rfind("file://", 0) == 0) {
        ref = ref.substr(7);
    }
    std::vector<std::filesystem::path> candidates;
    for (const std::string& r : {ref, percentDecoded(ref)}) {
        const std::filesystem::path p(r);
        candidates.push_back(p.is_absolute() ? p : folder / p);
        candidates.push_back(folder / p.filename());
    }
    for (const std::filesystem::path& c : candidates) {
        std::error_code ec;
        if (std::filesystem::is_regular_file(c, ec)) {
            return c;
        }
    }
    return {};
}

class TextureLoader {
public:
    TextureLoader(const aiScene& scene, const std::filesystem::path& model, const std::string& what,
                  MaterialImport& out)
        : scene_(scene), folder_(model.parent_path()), what_(what), out_(out) {}

    // The index in out.textures of the image `ref` names (loaded once), or -1 with a warning.
    std::int32_t load(const std::string& ref, const std::string& material) {
        const auto known = byRef_.find(ref);
        if (known != byRef_.end()) {
            return known->second;
        }
        MeshTexture tex;
        std::string why;
        if (const aiTexture* embedded = scene_.GetEmbeddedTexture(ref.c_str()); embedded != nullptr) {
            tex.source = "embedded texture " + ref;
            why = decodeEmbedded(*embedded, tex);
        } else {
            tex.source = ref;
            const std::filesystem::path file = findTexture(ref, folder_);
            if (file.empty()) {
                why = "not found";
            } else {
                std::string bytes;
                why = readFile(file, bytes);
                if (why.empty()) {
                    why = decode(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), tex);
                }
            }
        }
        if (why.empty() && bytes_ + tex.rgba.size() > limits::kMaxTextureBytes) {
            why = "does not fit: the model's textures take more than " +
                  std::to_string(limits::kMaxTextureBytes >> 20) + " MiB decoded (docs/LIMITS.md)";
        }
        std::int32_t index = -1;
        if (why.empty()) {
            bytes_ += tex.rgba.size();
            index = static_cast<std::int32_t>(out_.textures.size());
            out_.textures.push_back(std::move(tex));
        } else {
            out_.warnings.push_back(what_ + ": texture " + tex.source + " of material \"" + material + "\" " + why +
                                    "; the material is shown without it");
        }
        byRef_.emplace(ref, index);
        return index;
    }

private:
    static std::string decodeEmbedded(const aiTexture& t, MeshTexture& out) {
        if (t.pcData == nullptr) {
            return "has no data";
        }
        if (t.mHeight == 0) {  // compressed: mWidth bytes of an image file
            return decode(reinterpret_cast<const unsigned char*>(t.pcData), t.mWidth, out);
        }
        if (t.mWidth > static_cast<unsigned>(limits::kMaxTextureSide) ||
            t.mHeight > static_cast<unsigned>(limits::kMaxTextureSide) ||
            std::int64_t{t.mWidth} * t.mHeight > limits::kMaxTexturePixels) {
            return "is beyond the texture limits (docs/LIMITS.md)";
        }
        out.width = static_cast<int>(t.mWidth);
        out.height = static_cast<int>(t.mHeight);
        out.rgba.resize(std::size_t{4} * t.mWidth * t.mHeight);
        for (std::size_t i = 0; i < std::size_t{t.mWidth} * t.mHeight; ++i) {
            const aiTexel& x = t.pcData[i];
            out.rgba[4 * i] = x.r, out.rgba[4 * i + 1] = x.g, out.rgba[4 * i + 2] = x.b, out.rgba[4 * i + 3] = x.a;
        }
        return {};
    }

    const aiScene& scene_;
    std::filesystem::path folder_;
    const std::string& what_;
    MaterialImport& out_;
    std::map<std::string, std::int32_t> byRef_;
    std::size_t bytes_ = 0;
};

std::string textureRef(const aiMaterial& m, aiTextureType type) {
    aiString path;
    if (m.GetTextureCount(type) > 0 && m.GetTexture(type, 0, &path) == aiReturn_SUCCESS && path.length > 0) {
        return path.C_Str();
    }
    return {};
}

}  // namespace

MaterialImport extractMaterials(const aiScene& scene, const std::vector<char>& used, const std::filesystem::path& model,
                                const std::string& what) {
    MaterialImport out;
    out.compactOf.assign(scene.mNumMaterials, 0);
    TextureLoader loader(scene, model, what, out);
    const std::string ext = [&] {
        std::string e = model.extension().string();
        std::transform(e.begin(), e.end(), e.begin(),
                       [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        return e;
    }();
    const bool gltf = ext == ".gltf" || ext == ".glb";
    for (unsigned i = 0; i < scene.mNumMaterials && i < used.size(); ++i) {
        if (!used[i] || scene.mMaterials[i] == nullptr) {
            continue;
        }
        if (out.materials.size() >= limits::kMaxMaterials) {
            throw Error(what + ": the meshes use more than " + std::to_string(limits::kMaxMaterials) +
                        " materials (docs/LIMITS.md)");
        }
        const aiMaterial& m = *scene.mMaterials[i];
        MeshMaterial mat;
        aiString name;
        mat.name = m.Get(AI_MATKEY_NAME, name) == aiReturn_SUCCESS ? name.C_Str() : "";
        if (mat.name.empty()) {
            mat.name = "material " + std::to_string(i);
        }
        // Assimp's stand-in for a file without materials carries its own grey: not the file's.
        const bool standIn = mat.name == AI_DEFAULT_MATERIAL_NAME;
        std::string ref = textureRef(m, aiTextureType_BASE_COLOR);
        if (ref.empty()) {
            ref = textureRef(m, aiTextureType_DIFFUSE);
        }
        if (!ref.empty()) {
            mat.baseColorTexture = loader.load(ref, mat.name);
        }
        aiColor4D c(1, 1, 1, 1);
        // glTF multiplies its factor with the texture; in the other formats (Collada, FBX,
        // OBJ as viewers show it) a diffuse texture takes the place of the colour.
        const bool factor = !standIn && (gltf || ref.empty());
        if (factor && (m.Get(AI_MATKEY_BASE_COLOR, c) == aiReturn_SUCCESS ||
                       m.Get(AI_MATKEY_COLOR_DIFFUSE, c) == aiReturn_SUCCESS)) {
            const float rgba[4] = {c.r, c.g, c.b, c.a};
            for (int k = 0; k < 4; ++k) {
                mat.baseColor[k] = std::isfinite(rgba[k]) ? std::clamp(rgba[k], 0.0f, 1.0f) : 1.0f;
            }
        }
        const std::string normalRef = textureRef(m, aiTextureType_NORMALS);
        if (!normalRef.empty()) {
            mat.normalTexture = loader.load(normalRef, mat.name);
        }
        out.compactOf[i] = static_cast<std::uint32_t>(out.materials.size());
        out.materials.push_back(std::move(mat));
    }
    return out;
}

namespace {

template <typename T>
void putPod(std::string& out, const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

void putBytes(std::string& out, const void* data, std::size_t n) {
    putPod(out, static_cast<std::uint64_t>(n));
    out.append(static_cast<const char*>(data), n);
}

class Bytes {
public:
    Bytes(std::string_view in, const std::string& what) : in_(in), what_(what) {}
    template <typename T>
    T pod() {
        T v{};
        if (in_.size() < sizeof v) {
            fail();
        }
        std::memcpy(&v, in_.data(), sizeof v);
        in_.remove_prefix(sizeof v);
        return v;
    }
    std::string_view bytes() {
        const auto n = pod<std::uint64_t>();
        if (n > in_.size()) {
            fail();
        }
        const std::string_view s = in_.substr(0, static_cast<std::size_t>(n));
        in_.remove_prefix(static_cast<std::size_t>(n));
        return s;
    }
    bool done() const { return in_.empty(); }
    [[noreturn]] void fail() const { throw Error(what_ + ": the importer's answer is truncated or inconsistent"); }

private:
    std::string_view in_;
    const std::string& what_;
};

}  // namespace

std::string serializeMaterials(const std::vector<MeshMaterial>& materials, const std::vector<MeshTexture>& textures) {
    std::string out;
    putPod(out, static_cast<std::uint64_t>(materials.size()));
    for (const MeshMaterial& m : materials) {
        putBytes(out, m.name.data(), m.name.size());
        putPod(out, m.baseColor);
        putPod(out, m.baseColorTexture);
        putPod(out, m.normalTexture);
    }
    putPod(out, static_cast<std::uint64_t>(textures.size()));
    for (const MeshTexture& t : textures) {
        putPod(out, t.width);
        putPod(out, t.height);
        putBytes(out, t.source.data(), t.source.size());
        putBytes(out, t.rgba.data(), t.rgba.size());
    }
    return out;
}

void deserializeMaterials(std::string_view bytes, std::vector<MeshMaterial>& materials,
                          std::vector<MeshTexture>& textures, const std::string& what) {
    Bytes in(bytes, what);
    const auto count = in.pod<std::uint64_t>();
    if (count > limits::kMaxMaterials) {
        in.fail();
    }
    materials.clear();
    for (std::uint64_t i = 0; i < count; ++i) {
        MeshMaterial m;
        m.name = std::string(in.bytes());
        const auto color = in.pod<std::array<float, 4>>();
        std::copy(color.begin(), color.end(), m.baseColor);
        m.baseColorTexture = in.pod<std::int32_t>();
        m.normalTexture = in.pod<std::int32_t>();
        materials.push_back(std::move(m));
    }
    const auto textureCount = in.pod<std::uint64_t>();
    if (textureCount > 2 * limits::kMaxMaterials) {
        in.fail();
    }
    textures.clear();
    for (std::uint64_t i = 0; i < textureCount; ++i) {
        MeshTexture t;
        t.width = in.pod<int>();
        t.height = in.pod<int>();
        t.source = std::string(in.bytes());
        const std::string_view px = in.bytes();
        if (t.width <= 0 || t.height <= 0 || t.width > limits::kMaxTextureSide || t.height > limits::kMaxTextureSide ||
            px.size() != std::size_t{4} * static_cast<std::size_t>(t.width) * static_cast<std::size_t>(t.height)) {
            in.fail();
        }
        t.rgba.assign(px.begin(), px.end());
        textures.push_back(std::move(t));
    }
    for (const MeshMaterial& m : materials) {
        const auto ok = [&](std::int32_t t) { return t >= -1 && t < static_cast<std::int32_t>(textures.size()); };
        if (!ok(m.baseColorTexture) || !ok(m.normalTexture)) {
            in.fail();
        }
    }
    if (!in.done()) {
        in.fail();
    }
}

}  // namespace primshade::geometry::detail
