// The GLB writer of gltf.hpp: one buffer (indices, then each attribute tightly packed),
// one accessor and buffer view per attribute, the JSON chunk written by hand (a fixed
// structure of numbers and a few strings; no JSON library in this module).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "primshade/core/error.hpp"
#include "primshade/geometry/gltf.hpp"

namespace primshade::geometry {

namespace {

constexpr std::uint32_t kGlbMagic = 0x46546C67;   // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kChunkBin = 0x004E4942;   // "BIN\0"
constexpr int kFloat = 5126, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

std::string numberF(float v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v));
    return buf;
}

// A JSON string literal (the generator name may hold anything).
std::string quoted(const std::string& s) {
    std::string out = "\"";
    for (const char ch : s) {
        const auto c = static_cast<unsigned char>(ch);
        if (c == '"' || c == '\\') {
            out += '\\';
            out += ch;
        } else if (c < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out += buf;
        } else {
            out += ch;
        }
    }
    return out + "\"";
}

void appendU32(std::string& out, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) {
        out += static_cast<char>((v >> (8 * i)) & 0xFF);
    }
}

struct Attribute {
    const char* name;
    const char* type;  // SCALAR, VEC2, VEC3, VEC4
    int components;
    std::vector<float> data;
};

}  // namespace

std::string encodeGlb(const Mesh& mesh, const GltfSceneInfo& info) {
    const std::size_t n = mesh.vertexCount();
    if (mesh.indices.empty() || n == 0) {
        throw Error("glTF export: the mesh has no triangles");
    }
    std::vector<Attribute> attributes;
    attributes.push_back({"POSITION", "VEC3", 3, mesh.positions});
    attributes.push_back({"NORMAL", "VEC3", 3, mesh.normals});
    std::vector<float> tangents(4 * n, 0.0f);
    for (std::size_t i = 0; i < n; ++i) {
        for (int a = 0; a < 3; ++a) {
            tangents[4 * i + a] = i * 3 + a < mesh.tangents.size() ? mesh.tangents[3 * i + a] : 0.0f;
        }
        tangents[4 * i + 3] = 1.0f;
    }
    attributes.push_back({"TANGENT", "VEC4", 4, std::move(tangents)});
    if (mesh.uvs.size() == 2 * n) {
        std::vector<float> uvs = mesh.uvs;
        for (std::size_t i = 0; i < n; ++i) {
            uvs[2 * i + 1] = 1.0f - uvs[2 * i + 1];  // glTF's v runs down the image
        }
        attributes.push_back({"TEXCOORD_0", "VEC2", 2, std::move(uvs)});
    }
    std::vector<float> curvature = mesh.curvature;
    curvature.resize(n, 0.0f);
    attributes.push_back({"_CURVATURE", "SCALAR", 1, std::move(curvature)});
    for (const Attribute& a : attributes) {
        if (a.data.size() != static_cast<std::size_t>(a.components) * n) {
            throw Error(std::string("glTF export: the mesh's ") + a.name + " has the wrong length");
        }
    }

    // The binary chunk: indices first, then the attributes (every view 4-byte aligned).
    const std::size_t indexBytes = mesh.indices.size() * 4;
    std::size_t total = indexBytes;
    for (const Attribute& a : attributes) {
        total += a.data.size() * 4;
    }
    if (total > std::numeric_limits<std::uint32_t>::max() - 1024 * 1024) {
        throw Error("glTF export: the mesh is too large for one GLB buffer (4 GiB)");
    }
    std::uint32_t maxIndex = 0;
    for (const std::uint32_t i : mesh.indices) {
        if (i >= n) {
            throw Error("glTF export: an index is outside the mesh");
        }
        maxIndex = std::max(maxIndex, i);
    }
    std::string bin;
    bin.reserve(total);
    bin.append(reinterpret_cast<const char*>(mesh.indices.data()), indexBytes);

    std::string views = "{\"buffer\":0,\"byteOffset\":0,\"byteLength\":" + std::to_string(indexBytes) +
                        ",\"target\":" + std::to_string(kElementArrayBuffer) + "}";
    std::string accessors = "{\"bufferView\":0,\"componentType\":" + std::to_string(kUnsignedInt) +
                            ",\"count\":" + std::to_string(mesh.indices.size()) +
                            ",\"type\":\"SCALAR\",\"min\":[0],\"max\":[" + std::to_string(maxIndex) + "]}";
    std::string primitiveAttributes;
    for (std::size_t k = 0; k < attributes.size(); ++k) {
        const Attribute& a = attributes[k];
        const std::size_t offset = bin.size();
        bin.append(reinterpret_cast<const char*>(a.data.data()), a.data.size() * 4);
        views += ",{\"buffer\":0,\"byteOffset\":" + std::to_string(offset) +
                 ",\"byteLength\":" + std::to_string(a.data.size() * 4) +
                 ",\"target\":" + std::to_string(kArrayBuffer) + "}";
        accessors += ",{\"bufferView\":" + std::to_string(k + 1) + ",\"componentType\":" + std::to_string(kFloat) +
                     ",\"count\":" + std::to_string(n) + ",\"type\":\"" + a.type + "\"";
        if (std::strcmp(a.name, "POSITION") == 0) {  // required by glTF for positions
            float lo[3], hi[3];
            for (int c = 0; c < 3; ++c) {
                lo[c] = std::numeric_limits<float>::infinity();
                hi[c] = -lo[c];
            }
            for (std::size_t i = 0; i < n; ++i) {
                for (int c = 0; c < 3; ++c) {
                    lo[c] = std::min(lo[c], a.data[3 * i + c]);
                    hi[c] = std::max(hi[c], a.data[3 * i + c]);
                }
            }
            accessors += ",\"min\":[" + numberF(lo[0]) + "," + numberF(lo[1]) + "," + numberF(lo[2]) + "],\"max\":[" +
                         numberF(hi[0]) + "," + numberF(hi[1]) + "," + numberF(hi[2]) + "]";
        }
        accessors += "}";
        primitiveAttributes += std::string(k ? "," : "") + "\"" + a.name + "\":" + std::to_string(k + 1);
    }
    while (bin.size() % 4 != 0) {
        bin += '\0';
    }

    // The node's matrix: glTF stores the column-vector matrix column-major, which is the
    // row-vector Mat4d row by row.
    std::string matrix;
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) {
            if (r || c) {
                matrix += ',';
            }
            matrix += number(info.objectToWorld[r][c]);
        }
    }
    const Vec3d& c = info.framing.center;
    std::string json = "{\"asset\":{\"version\":\"2.0\",\"generator\":" + quoted(info.generator) +
                       "},\"scene\":0,\"scenes\":[{\"nodes\":[0],\"extras\":{\"primshade\":{\"format\":1,"
                       "\"framing\":{\"center\":[" +
                       number(c[0]) + "," + number(c[1]) + "," + number(c[2]) +
                       "],\"radius\":" + number(info.framing.radius) + "},\"up\":" + (info.zUp ? "\"z\"" : "\"y\"") +
                       ",\"generator\":" + quoted(info.generator) + "}}}],\"nodes\":[{\"mesh\":0,\"matrix\":[" +
                       matrix + "]}],\"meshes\":[{\"primitives\":[{\"attributes\":{" + primitiveAttributes +
                       "},\"indices\":0,\"mode\":4}]}],\"accessors\":[" + accessors + "],\"bufferViews\":[" + views +
                       "],\"buffers\":[{\"byteLength\":" + std::to_string(bin.size()) + "}]}";
    while (json.size() % 4 != 0) {
        json += ' ';
    }

    std::string out;
    out.reserve(12 + 8 + json.size() + 8 + bin.size());
    appendU32(out, kGlbMagic);
    appendU32(out, 2);
    appendU32(out, static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
    appendU32(out, static_cast<std::uint32_t>(json.size()));
    appendU32(out, kChunkJson);
    out += json;
    appendU32(out, static_cast<std::uint32_t>(bin.size()));
    appendU32(out, kChunkBin);
    out += bin;
    return out;
}

}  // namespace primshade::geometry
