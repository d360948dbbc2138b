// Procedural test assets for SPEC §4c (albedo, materials, normal maps): small PNG, glTF
// and OBJ + .mtl files written by the tests into a temporary folder (nothing committed).
// Links Debian's libstb (stb_image_write) through PkgConfig::STB.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <stb_image_write.h>

namespace primshade::test {

using Rgba8 = std::array<std::uint8_t, 4>;

// A w x h RGBA8 image, row 0 at the top.
struct Image8 {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;
    void set(int x, int y, Rgba8 c) {
        for (int k = 0; k < 4; ++k) {
            rgba[4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) +
                 static_cast<std::size_t>(k)] = c[static_cast<std::size_t>(k)];
        }
    }
};

// The asymmetric checker of the known-answer tests: 2 x 2 cells of four colours, so a
// flip or a turn of the UVs changes which colour lands where (as seen in the image:
// top-left red, top-right green, bottom-left blue, bottom-right grey).
inline constexpr Rgba8 kTopLeft{255, 0, 0, 255}, kTopRight{0, 255, 0, 255}, kBottomLeft{0, 0, 255, 255},
    kBottomRight{128, 128, 128, 255};
inline Image8 asymmetricChecker(int size) {
    Image8 img{size, size, std::vector<std::uint8_t>(std::size_t{4} * size * size)};
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            const bool right = x >= size / 2, bottom = y >= size / 2;
            img.set(x, y, bottom ? (right ? kBottomRight : kBottomLeft) : (right ? kTopRight : kTopLeft));
        }
    }
    return img;
}

// A tangent-space normal map whose left half tilts the normal toward -u by `tiltDeg`
// and whose right half is flat (0.5, 0.5, 1).
inline Image8 halfTiltedNormalMap(int size, double tiltDeg) {
    Image8 img{size, size, std::vector<std::uint8_t>(std::size_t{4} * size * size)};
    const double t = tiltDeg * 3.14159265358979 / 180;
    const auto enc = [](double v) { return static_cast<std::uint8_t>(std::lround((v * 0.5 + 0.5) * 255)); };
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            const bool left = x < size / 2;
            img.set(x, y, left ? Rgba8{enc(-std::sin(t)), 128, enc(std::cos(t)), 255} : Rgba8{128, 128, 255, 255});
        }
    }
    return img;
}

inline void writePng(const std::filesystem::path& path, const Image8& img) {
    if (stbi_write_png(path.string().c_str(), img.width, img.height, 4, img.rgba.data(), img.width * 4) == 0) {
        throw std::runtime_error("cannot write " + path.string());
    }
}

inline std::string base64(const std::string& bytes) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    std::size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                           (static_cast<unsigned char>(bytes[i + 1]) << 8) | static_cast<unsigned char>(bytes[i + 2]);
        out += {k[(v >> 18) & 63], k[(v >> 12) & 63], k[(v >> 6) & 63], k[v & 63]};
    }
    if (i + 1 == bytes.size()) {
        const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
        out += {k[(v >> 18) & 63], k[(v >> 12) & 63], '=', '='};
    } else if (i + 2 == bytes.size()) {
        const unsigned v =
            (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8);
        out += {k[(v >> 18) & 63], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
    }
    return out;
}

inline std::string fileBytes(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void writeText(const std::filesystem::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
}

// What a glTF quad carries. The quad spans [-1, 1]^2 in z = 0 facing +Z, the image upright
// when seen from +Z (glTF UV (0, 0) at the top-left corner (-1, 1)).
struct GltfQuad {
    std::string baseColorImage;  // a file name next to the .gltf, "data:" for embedded, "" none
    std::string embeddedPng;     // the PNG file embedded when baseColorImage == "data:"
    std::string normalImage;     // a file name next to the .gltf, "" none
    std::array<float, 4> factor{1, 1, 1, 1};
    bool vertexColors = false;  // COLOR_0: corners red, green, blue, white (in vertex order)
    std::string materialName = "Checker";
};

// Writes the quad as a .gltf with its buffer as a data URI.
inline void writeGltfQuad(const std::filesystem::path& path, const GltfQuad& q) {
    const float pos[12] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
    const float nrm[12] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    const float uv[8] = {0, 1, 1, 1, 1, 0, 0, 0};
    const float col[16] = {1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1, 1, 1, 1, 1};
    const std::uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
    std::string buf;
    const auto add = [&](const void* p, std::size_t n) { buf.append(static_cast<const char*>(p), n); };
    add(pos, sizeof pos);  // 0: 48
    add(nrm, sizeof nrm);  // 48: 48
    add(uv, sizeof uv);    // 96: 32
    add(col, sizeof col);  // 128: 64
    add(idx, sizeof idx);  // 192: 12
    buf.append(4, '\0');
    std::string images, textures,
        pbr = "\"baseColorFactor\":[" + std::to_string(q.factor[0]) + "," + std::to_string(q.factor[1]) + "," +
              std::to_string(q.factor[2]) + "," + std::to_string(q.factor[3]) + "]";
    std::string normal;
    int n = 0;
    const auto addImage = [&](const std::string& uri) {
        images += std::string(images.empty() ? "" : ",") + "{\"uri\":\"" + uri + "\"}";
        textures += std::string(textures.empty() ? "" : ",") + "{\"source\":" + std::to_string(n) + "}";
        return n++;
    };
    if (!q.baseColorImage.empty()) {
        const std::string uri =
            q.baseColorImage == "data:" ? "data:image/png;base64," + base64(q.embeddedPng) : q.baseColorImage;
        pbr += ",\"baseColorTexture\":{\"index\":" + std::to_string(addImage(uri)) + "}";
    }
    if (!q.normalImage.empty()) {
        normal = ",\"normalTexture\":{\"index\":" + std::to_string(addImage(q.normalImage)) + "}";
    }
    std::string attributes = "\"POSITION\":0,\"NORMAL\":1,\"TEXCOORD_0\":2";
    if (q.vertexColors) {
        attributes += ",\"COLOR_0\":3";
    }
    std::string j =
        "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],";
    j += "\"meshes\":[{\"primitives\":[{\"attributes\":{" + attributes + "},\"indices\":4,\"material\":0}]}],";
    j += "\"materials\":[{\"name\":\"" + q.materialName + "\",\"pbrMetallicRoughness\":{" + pbr + "}" + normal + "}],";
    if (!images.empty()) {
        j += "\"images\":[" + images + "],\"textures\":[" + textures + "],";
    }
    j += "\"buffers\":[{\"byteLength\":" + std::to_string(buf.size()) +
         ",\"uri\":\"data:application/octet-stream;base64," + base64(buf) + "\"}],";
    j += "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":48},{\"buffer\":0,\"byteOffset\":48,"
         "\"byteLength\":48},{\"buffer\":0,\"byteOffset\":96,\"byteLength\":32},{\"buffer\":0,\"byteOffset\":128,"
         "\"byteLength\":64},{\"buffer\":0,\"byteOffset\":192,\"byteLength\":12}],";
    j += "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\",\"min\":[-1,-1,0],"
         "\"max\":[1,1,0]},{\"bufferView\":1,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\"},{\"bufferView\":2,"
         "\"componentType\":5126,\"count\":4,\"type\":\"VEC2\"},{\"bufferView\":3,\"componentType\":5126,\"count\":4,"
         "\"type\":\"VEC4\"},{\"bufferView\":4,\"componentType\":5123,\"count\":6,\"type\":\"SCALAR\"}]}";
    writeText(path, j);
}

// Two quads side by side in one OBJ (x in [-2, 0] material "Left", [0, 2] material
// "Right"), with an .mtl giving Kd of each; `leftTexture` (a file name) as Left's map_Kd.
inline void writeTwoMaterialObj(const std::filesystem::path& path, const std::string& leftTexture,
                                std::array<float, 3> leftKd, std::array<float, 3> rightKd) {
    const std::filesystem::path mtl = path.parent_path() / (path.stem().string() + ".mtl");
    std::string m = "newmtl Left\nKd " + std::to_string(leftKd[0]) + " " + std::to_string(leftKd[1]) + " " +
                    std::to_string(leftKd[2]) + "\n";
    if (!leftTexture.empty()) {
        m += "map_Kd " + leftTexture + "\n";
    }
    m += "newmtl Right\nKd " + std::to_string(rightKd[0]) + " " + std::to_string(rightKd[1]) + " " +
         std::to_string(rightKd[2]) + "\n";
    writeText(mtl, m);
    std::string o = "mtllib " + mtl.filename().string() + "\n";
    o += "v -2 -1 0\nv 0 -1 0\nv 0 1 0\nv -2 1 0\nv 0 -1 0\nv 2 -1 0\nv 2 1 0\nv 0 1 0\n";
    o += "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n";
    o += "usemtl Left\nf 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n";
    o += "usemtl Right\nf 5/1/1 6/2/1 7/3/1\nf 5/1/1 7/3/1 8/4/1\n";
    writeText(path, o);
}

}  // namespace primshade::test
