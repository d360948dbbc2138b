// The exported look against `primshade render` (issue 20's correctness harness).
//
// For each preset and several meshes no one on the team made (assimp-testmodels), the test
// runs `primshade render MESH --gbuffer-out g.exr -o r.pfm`, then draws the exported
// function on that G-buffer with a minimal GL program written here: a full-screen
// triangle, the G-buffer's planes as float textures, a main() that calls
// primshade_shade(P, N, T, K, time) and nothing of primshade's but the exported text. The
// host's part is what any host does: the uniforms the export names (the view matrix of the
// G-buffer's header, the depth range), and for --uniforms the blocks filled from core's
// resolveFrame. The coverage A is the host's: it composes the returned colour over the
// background in the style's blend space, as render does (a host blending in linear light
// differs only on silhouette pixels).
//
// Tolerance: the GL/C++ parity bars of tests/gl/shading_test.cpp, on display values
// (sRGB-encoded, 8-bit scale): mean |export - render| <= 1/255 over RGB, at most 0.5% of the
// pixels off by more than 8/255 (steps of the model: smoothed hard steps and ramp bands
// where GLSL's acos and sin differ from the C++ engine's by a few 1e-4 radians). The
// measured numbers are printed per case (docs/export.md lists them).
//
// GLSL 4.50 runs on the test's OpenGL 4.5 core context; GLSL ES 3.00 on an OpenGL ES 3.0
// context made here from Mesa's surfaceless EGL platform (llvmpipe).
#include <gtest/gtest.h>

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "primshade/core/color.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/presets.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/gl/export.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"
#include "tests/gl/gl_test_support.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;

constexpr const char* kModels = "/usr/share/assimp/models";
constexpr int kWidth = 192, kHeight = 144;

// The parity bars (tests/gl/shading_test.cpp).
constexpr double kMeanBar = 1.0 / 255;
constexpr double kOverBar = 8.0 / 255;
constexpr double kOverFraction = 0.005;

struct Meshes {
    const char* name;
    const char* path;  // under kModels
};
const Meshes kMeshes[] = {
    {"spider", "OBJ/spider.obj"},
    {"wuson", "PLY/Wuson.ply"},
    {"engine", "glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb"},
};

// The renders, shared by the four tests (each runs in its own process): a folder named
// after the primshade binary (its path and modification time), so a rebuilt binary renders
// again and the folders of its older builds are removed. Two processes rendering the same
// file at once is harmless (render renames complete files into place).
fs::path workDir() {
    const std::string binary = std::to_string(std::hash<std::string>{}(PRIMSHADE_CLI));
    const auto stamp = fs::last_write_time(PRIMSHADE_CLI).time_since_epoch().count();
    const std::string prefix = "primshade_export_harness_" + binary + "_";
    const fs::path d = fs::temp_directory_path() / (prefix + std::to_string(stamp));
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(fs::temp_directory_path(), ec)) {
        const std::string name = e.path().filename().string();
        if (name.rfind(prefix, 0) == 0 && e.path() != d) {
            fs::remove_all(e.path(), ec);
        }
    }
    fs::create_directories(d);
    return d;
}

// `primshade render` of mesh with preset at time t: the image (linear, PFM) and G-buffer.
bool renderWithPrimshade(const std::string& mesh, const std::string& style, double time, const fs::path& image,
                         const fs::path& gbuffer) {
    const std::string cmd = std::string(PRIMSHADE_CLI) + " render " + mesh + " -s " + style + " --size " +
                            std::to_string(kWidth) + "x" + std::to_string(kHeight) + " --time " + std::to_string(time) +
                            " -q -o " + image.string() + " --gbuffer-out " + gbuffer.string();
    return std::system(cmd.c_str()) == 0;
}

// ---- the host: a minimal GL program around the exported code --------------------------

const char* kVertex450 =
    "#version 450 core\nvoid main() { vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);"
    " gl_Position = vec4(2.0 * p - 1.0, 0.0, 1.0); }\n";
const char* kVertexEs =
    "#version 300 es\nvoid main() { vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));"
    " gl_Position = vec4(2.0 * p - 1.0, 0.0, 1.0); }\n";

// The host's main(): the G-buffer's planes at this pixel into primshade_shade.
const char* kHostMain =
    "uniform highp sampler2D uNormal;\n"
    "uniform highp sampler2D uPosition;\n"
    "uniform highp sampler2D uTangent;\n"
    "uniform highp sampler2D uKappaCover;\n"
    "uniform float uTime;\n"
    "out vec4 outColor;\n"
    "void main() {\n"
    "    ivec2 q = ivec2(gl_FragCoord.xy);\n"
    "    vec4 ka = texelFetch(uKappaCover, q, 0);\n"
    "    vec3 n = ka.y > 0.0 ? texelFetch(uNormal, q, 0).xyz : vec3(0.0);\n"
    "    outColor = primshade_shade(texelFetch(uPosition, q, 0).xyz, n, texelFetch(uTangent, q, 0).xyz, ka.x, uTime);\n"
    "}\n";

GLuint compile(GLenum stage, const std::string& text) {
    const GLuint s = glCreateShader(stage);
    const char* src = text.c_str();
    glShaderSource(s, 1, &src, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        char log[2048] = {};
        glGetShaderInfoLog(s, sizeof log, nullptr, log);
        ADD_FAILURE() << "the host shader does not compile: " << log;
    }
    return s;
}

GLuint hostProgram(const std::string& exported, bool es) {
    const std::string frag = (es ? "#version 300 es\n" : "#version 450 core\n") + exported +
                             (es ? "precision highp float;\n" : "") + kHostMain;
    const GLuint vs = compile(GL_VERTEX_SHADER, es ? kVertexEs : kVertex450);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, frag);
    const GLuint p = glCreateProgram();
    glAttachShader(p, vs);
    glAttachShader(p, fs);
    glLinkProgram(p);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    EXPECT_EQ(ok, GL_TRUE) << "the host program does not link";
    return p;
}

// A plane set of the G-buffer as an RGBA32F texture, GL's row 0 the image's bottom row.
GLuint planeTexture(const image::GBuffer& g, const std::vector<const std::vector<float>*>& planes) {
    std::vector<float> texels(g.pixelCount() * 4, 0.0f);
    for (int y = 0; y < g.height; ++y) {
        for (int x = 0; x < g.width; ++x) {
            const std::size_t src = static_cast<std::size_t>(g.height - 1 - y) * g.width + x;
            const std::size_t dst = (static_cast<std::size_t>(y) * g.width + x) * 4;
            for (std::size_t c = 0; c < planes.size(); ++c) {
                texels[dst + c] = planes[c]->empty() ? 0.0f : (*planes[c])[src];
            }
        }
    }
    GLuint t = 0;
    glGenTextures(1, &t);
    glBindTexture(GL_TEXTURE_2D, t);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, g.width, g.height, 0, GL_RGBA, GL_FLOAT, texels.data());
    return t;
}

// A row-vector matrix's 3x3 as GL's column-major mat3 of the same map (d' = M3^T d).
void setMat3(GLuint program, const char* name, const Mat4d& m) {
    const GLint at = glGetUniformLocation(program, name);
    if (at < 0) {
        return;
    }
    float v[9];
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
            v[r * 3 + c] = static_cast<float>(m[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)]);
        }
    }
    glUniformMatrix3fv(at, 1, GL_FALSE, v);
}

Mat4d product(const Mat4d& a, const Mat4d& b) {
    Mat4d m{};
    for (std::size_t r = 0; r < 4; ++r) {
        for (std::size_t c = 0; c < 4; ++c) {
            for (std::size_t k = 0; k < 4; ++k) {
                m[r][c] += a[r][k] * b[k][c];
            }
        }
    }
    return m;
}

// --uniforms: the host resolves the frame with core's resolveFrame (G-buffer camera, time)
// and uploads FrameUniforms into the four blocks and the plain uniforms.
void uploadFrame(GLuint program, const FrameUniforms& f, std::vector<GLuint>& buffers) {
    struct Block {
        const char* name;
        const void* data;
        std::size_t bytes;
    };
    const Block blocks[] = {{"LayerBlock", f.layers.data(), f.layers.size() * sizeof(LayerUniforms)},
                            {"StopBlock", f.stops.data(), f.stops.size() * sizeof(RampStopUniform)},
                            {"CurveBlock", f.curves.data(), f.curves.size() * sizeof(CurveUniform)},
                            {"KeyBlock", f.keys.data(), f.keys.size() * sizeof(CurveKeyUniform)}};
    GLuint binding = 0;
    for (const Block& b : blocks) {
        const GLuint index = glGetUniformBlockIndex(program, b.name);
        if (index == GL_INVALID_INDEX) {
            continue;  // optimised out
        }
        GLint size = 0;
        glGetActiveUniformBlockiv(program, index, GL_UNIFORM_BLOCK_DATA_SIZE, &size);
        std::vector<unsigned char> bytes(static_cast<std::size_t>(size), 0);
        if (b.bytes > 0) {  // an empty vector's data() may be null, which memcpy forbids
            std::memcpy(bytes.data(), b.data, std::min(b.bytes, bytes.size()));
        }
        GLuint buffer = 0;
        glGenBuffers(1, &buffer);
        glBindBuffer(GL_UNIFORM_BUFFER, buffer);
        glBufferData(GL_UNIFORM_BUFFER, static_cast<GLsizeiptr>(bytes.size()), bytes.data(), GL_STATIC_DRAW);
        glUniformBlockBinding(program, index, binding);
        glBindBufferBase(GL_UNIFORM_BUFFER, binding, buffer);
        buffers.push_back(buffer);
        ++binding;
    }
    const auto i1 = [&](const char* n, int v) { glUniform1i(glGetUniformLocation(program, n), v); };
    const auto f1 = [&](const char* n, float v) { glUniform1f(glGetUniformLocation(program, n), v); };
    i1("uLayerCount", static_cast<int>(f.layers.size()));
    glUniform4fv(glGetUniformLocation(program, "primshade_base"), 1, f.base);
    glUniform4fv(glGetUniformLocation(program, "primshade_background"), 1, f.background);
    i1("primshade_transparent", f.transparent);
    i1("primshade_blendSpace", f.blendSpace);
    f1("primshade_curvatureScale", f.curvatureScale);
    i1("primshade_needsDepth", f.needsDepth ? 1 : 0);
    f1("primshade_depthNear", f.depthNear);
    f1("primshade_depthScale", f.depthScale);
    f1("primshade_distance", 0.0f);
}

// Draws the exported code on the G-buffer; returns what primshade_shade returned (linear
// RGBA), top row first.
image::ImageF drawExported(const gl::GlslExport& exported, bool es, bool uniforms, const Style& style,
                           const image::GBuffer& g, double time) {
    // The target first: texture unit 0 is bound to it only until the G-buffer's planes are.
    GLuint target = 0, fbo = 0, vao = 0;
    glActiveTexture(GL_TEXTURE0);
    glGenTextures(1, &target);
    glBindTexture(GL_TEXTURE_2D, target);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, g.width, g.height);
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, target, 0);
    EXPECT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), static_cast<GLenum>(GL_FRAMEBUFFER_COMPLETE));
    const GLuint program = hostProgram(exported.glsl, es);
    glUseProgram(program);
    const GLuint textures[] = {planeTexture(g, {&g.nx, &g.ny, &g.nz}), planeTexture(g, {&g.px, &g.py, &g.pz}),
                               planeTexture(g, {&g.tx, &g.ty, &g.tz}), planeTexture(g, {&g.k, &g.a})};
    const char* samplers[] = {"uNormal", "uPosition", "uTangent", "uKappaCover"};
    for (int i = 0; i < 4; ++i) {
        glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(i));
        glBindTexture(GL_TEXTURE_2D, textures[i]);
        glUniform1i(glGetUniformLocation(program, samplers[i]), i);
    }
    glUniform1f(glGetUniformLocation(program, "uTime"), static_cast<float>(time));
    std::vector<GLuint> buffers;
    if (uniforms) {
        uploadFrame(program, resolveFrame(style, cpu::frameContextFor(g, time)), buffers);
    } else {
        // The uniforms the export names (GlslExport::hostUniforms), from the G-buffer header.
        if (g.worldToCamera) {
            const Mat4d objectToView = g.objectToWorld ? product(*g.objectToWorld, *g.worldToCamera) : *g.worldToCamera;
            if (const GLint at = glGetUniformLocation(program, "primshade_objectToView"); at >= 0) {
                float v[16];  // row vectors (p' = p M) as GL's column-major matrix of the same map
                for (std::size_t k = 0; k < 16; ++k) {
                    v[k] = static_cast<float>(objectToView[k / 4][k % 4]);
                }
                glUniformMatrix4fv(at, 1, GL_FALSE, v);
            }
            setMat3(program, "primshade_viewFromWorld", *g.worldToCamera);
            setMat3(program, "primshade_viewFromObject",
                    g.objectToWorld ? product(*g.objectToWorld, *g.worldToCamera) : *g.worldToCamera);
        }
        const std::array<double, 2> range = g.depthRange.value_or(std::array<double, 2>{0, 1});
        glUniform1f(glGetUniformLocation(program, "primshade_depthNear"), static_cast<float>(range[0]));
        glUniform1f(glGetUniformLocation(program, "primshade_depthScale"),
                    static_cast<float>(1.0 / (range[1] - range[0])));
    }
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glViewport(0, 0, g.width, g.height);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    std::vector<float> pixels(g.pixelCount() * 4);
    glReadPixels(0, 0, g.width, g.height, GL_RGBA, GL_FLOAT, pixels.data());
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
    image::ImageF out(g.width, g.height, 4);
    for (int y = 0; y < g.height; ++y) {
        std::memcpy(out.row(g.height - 1 - y), pixels.data() + static_cast<std::size_t>(y) * g.width * 4,
                    sizeof(float) * 4 * static_cast<std::size_t>(g.width));
    }
    glDeleteVertexArrays(1, &vao);
    glDeleteFramebuffers(1, &fbo);
    glDeleteTextures(1, &target);
    glDeleteTextures(4, textures);
    if (!buffers.empty()) {
        glDeleteBuffers(static_cast<GLsizei>(buffers.size()), buffers.data());
    }
    glDeleteProgram(program);
    return out;
}

// The host's composite with coverage A, in the style's blend space (render's rule), as the
// linear RGB of a PFM: premultiplied over nothing when the background is transparent.
image::ImageF composite(const image::ImageF& shaded, const Style& style, const image::GBuffer& g) {
    const bool srgb = style.blendSpace == BlendSpace::Srgb;
    const auto toBlend = [&](float x) { return srgb ? linearToSrgb(x) : x; };
    const auto fromBlend = [&](float x) { return srgb ? srgbToLinear(x) : x; };
    const Color& bgFile = style.background.color;
    const float bg[3] = {srgbToLinear(static_cast<float>(bgFile.r)), srgbToLinear(static_cast<float>(bgFile.g)),
                         srgbToLinear(static_cast<float>(bgFile.b))};
    image::ImageF out(g.width, g.height, 3);
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        const float A = g.a.empty() ? 1.0f : g.a[i];
        for (std::size_t c = 0; c < 3; ++c) {
            const float s = shaded.data[i * 4 + c];
            if (style.background.transparent) {
                out.data[i * 3 + c] = A > 0 ? s * A : 0.0f;
            } else {
                out.data[i * 3 + c] = A > 0 ? fromBlend(toBlend(bg[c]) * (1 - A) + toBlend(s) * A) : bg[c];
            }
        }
    }
    return out;
}

struct Difference {
    double mean = 0, max = 0, fractionOver = 0;
};

// On display values (sRGB-encoded, clamped), as a PNG of each would hold them.
Difference difference(const image::ImageF& a, const image::ImageF& b) {
    Difference d;
    std::size_t over = 0;
    double sum = 0;
    const std::size_t pixels = static_cast<std::size_t>(a.width) * a.height;
    for (std::size_t i = 0; i < pixels; ++i) {
        bool bad = false;
        for (std::size_t c = 0; c < 3; ++c) {
            const auto display = [](float x) { return std::clamp(linearToSrgb(std::max(x, 0.0f)), 0.0f, 1.0f); };
            const double e = std::abs(display(a.data[i * 3 + c]) - display(b.data[i * 3 + c]));
            sum += e;
            d.max = std::max(d.max, e);
            bad = bad || e > kOverBar;
        }
        over += bad ? 1 : 0;
    }
    d.mean = sum / static_cast<double>(pixels * 3);
    d.fractionOver = static_cast<double>(over) / static_cast<double>(pixels);
    return d;
}

// ---- GLSL ES 3.00: an OpenGL ES 3 context on Mesa's surfaceless EGL platform -----------

class EsContext {
public:
    EsContext() {
        const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
        if (client == nullptr || std::strstr(client, "EGL_MESA_platform_surfaceless") == nullptr) {
            why_ = "no EGL_MESA_platform_surfaceless";
            return;
        }
        display_ = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        EGLint major = 0, minor = 0;
        if (display_ == EGL_NO_DISPLAY || eglInitialize(display_, &major, &minor) != EGL_TRUE ||
            eglBindAPI(EGL_OPENGL_ES_API) != EGL_TRUE) {
            why_ = "no ES display";
            return;
        }
        // Surfaceless: no config where EGL_KHR_no_config_context allows (as gl::Context does).
        EGLConfig config = EGL_NO_CONFIG_KHR;
        const char* ext = eglQueryString(display_, EGL_EXTENSIONS);
        if (ext == nullptr || std::strstr(ext, "EGL_KHR_no_config_context") == nullptr) {
            const EGLint attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_NONE};
            EGLint count = 0;
            if (eglChooseConfig(display_, attribs, &config, 1, &count) != EGL_TRUE || count < 1) {
                why_ = "no ES 3 config";
                return;
            }
        }
        const EGLint ctxAttribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0, EGL_NONE};
        context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, ctxAttribs);
        if (context_ == EGL_NO_CONTEXT ||
            eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) != EGL_TRUE) {
            why_ = "no ES 3.0 context";
        }
    }
    ~EsContext() {
        if (context_ != EGL_NO_CONTEXT) {
            eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            eglDestroyContext(display_, context_);
        }
    }
    EsContext(const EsContext&) = delete;
    EsContext& operator=(const EsContext&) = delete;
    const std::string& why() const { return why_; }

private:
    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
    std::string why_;
};

// ---- the cases ------------------------------------------------------------------------

struct Case {
    std::string preset;  // a preset's name, or "anchored" (anchoredStyle)
    double time;
};

// hair-sheen with anchored lights (SPEC §3, each with its normal; the exported code solves
// them per fragment): a diffuse anchor (l = n), a mixed one (0 < α < 1 and λ: the damped
// steps) and an anisotropic highlight, the anisotropic ones with their tangents (without,
// render takes the mesh's at the point, which the export does not have: it warns).
Style anchoredStyle() {
    Style s = loadStyleOrPreset("builtin:hair-sheen");
    s.name = "anchored";
    s.layers[0].light.anchor = LightAnchor{{0, 0, 0}, Vec3d{0.1, 1, 0.3}, std::nullopt};
    s.layers[1].specularity = 0.7;
    s.layers[1].light.anchor = LightAnchor{{0.1, 0.2, 0}, Vec3d{0.2, 0.9, 0.4}, Vec3d{0, 0.3, 1}};
    s.layers[2].light.anchor = LightAnchor{{0, 0, 0.1}, Vec3d{0.5, 0.5, 0.7}, Vec3d{1, 0, 0}};
    return s;
}

std::vector<Case> cases() {
    std::vector<Case> out;
    for (const std::string& p : presetStyleNames()) {
        // Cast shadows (SPEC §3b) are not exported (exportGlsl warns): the presets whose
        // lights cast are not compared with render.
        const Style style = loadStyleOrPreset("builtin:" + p);
        if (std::none_of(style.layers.begin(), style.layers.end(),
                         [](const Layer& layer) { return layer.light.shadows.has_value(); })) {
            out.push_back({p, 0.0});
        }
    }
    // Time-driven presets later in their animation (time curves evaluated by the code).
    out.push_back({"sunset", 5.5});
    out.push_back({"light-sweep", 2.7});
    out.push_back({"anchored", 0.0});
    return out;
}

void runHarness(bool es, bool uniforms) {
    const fs::path dir = workDir();
    double worstMean = 0, worstFraction = 0;
    for (const Case& c : cases()) {
        const bool anchored = c.preset == "anchored";
        Style style = anchored ? anchoredStyle() : loadStyleOrPreset("builtin:" + c.preset);
        // Lines (SPEC §6b) are strokes render draws from the mesh over the shading, not part
        // of the exported per-pixel function (exportGlsl warns): render draws the style
        // without them here, so the shading is what is compared.
        const bool withoutLines = !style.lines.empty();
        style.lines.clear();
        const fs::path styleFile = dir / (c.preset + ".json");
        if (anchored || withoutLines) {
            saveStyle(style, styleFile);
        }
        gl::GlslExportOptions options;
        options.dialect = es ? gl::GlslDialect::Es300 : gl::GlslDialect::Core450;
        options.uniforms = uniforms;
        const gl::GlslExport exported = gl::exportGlsl(style, options);
        for (const Meshes& m : kMeshes) {
            const fs::path gfile = dir / (c.preset + "_" + m.name + "_" + std::to_string(c.time) + ".exr");
            const fs::path imageT = dir / (c.preset + "_" + m.name + "_" + std::to_string(c.time) + ".pfm");
            if (!fs::exists(gfile)) {
                const std::string styleArg = anchored || withoutLines ? styleFile.string() : "builtin:" + c.preset;
                ASSERT_TRUE(renderWithPrimshade(std::string(kModels) + "/" + m.path, styleArg, c.time, imageT, gfile))
                    << c.preset << " " << m.name;
            }
            const image::GBuffer g = image::readGBuffer(gfile);
            const image::ImageF rendered = image::readPfm(imageT);
            const image::ImageF shaded = drawExported(exported, es, uniforms, style, g, c.time);
            const image::ImageF mine = composite(shaded, style, g);
            const Difference d = difference(mine, rendered);
            std::printf("%s %s%s t=%.1f on %s: mean %.3f/255, max %.1f/255, over 8/255 %.3f%%\n", c.preset.c_str(),
                        es ? "ES 3.00" : "GLSL 4.50", uniforms ? " --uniforms" : "", c.time, m.name, d.mean * 255,
                        d.max * 255, 100 * d.fractionOver);
            worstMean = std::max(worstMean, d.mean);
            worstFraction = std::max(worstFraction, d.fractionOver);
            EXPECT_LE(d.mean, kMeanBar) << c.preset << " on " << m.name;
            EXPECT_LE(d.fractionOver, kOverFraction) << c.preset << " on " << m.name;
            // PRIMSHADE_EXPORT_HARNESS_IMAGES=DIR: both pictures as PNGs (docs/export.md's).
            if (const char* images = std::getenv("PRIMSHADE_EXPORT_HARNESS_IMAGES")) {
                const std::string base = std::string(images) + "/" + c.preset + "_" + m.name +
                                         (c.time > 0 ? "_t" + std::to_string(static_cast<int>(c.time)) : "");
                const auto display = [](image::ImageF im) {
                    for (float& x : im.data) {
                        x = linearToSrgb(std::max(x, 0.0f));
                    }
                    return im;
                };
                image::writePng(base + (es ? "_es" : "") + (uniforms ? "_uniforms" : "") + "_export.png",
                                display(mine));
                image::writePng(base + "_render.png", display(rendered));
            }
            if (d.mean > kMeanBar || d.fractionOver > kOverFraction) {
                test::writeDiffImages(c.preset + "_" + m.name + (es ? "_es" : "") + (uniforms ? "_u" : ""), mine,
                                      rendered);
            }
        }
    }
    std::printf("worst: mean %.3f/255, over 8/255 %.3f%%\n", worstMean * 255, 100 * worstFraction);
}

TEST(ExportHarness, Glsl450InlinedMatchesRender) {
    test::glContext().makeCurrent();
    runHarness(false, false);
}

TEST(ExportHarness, Glsl450UniformsMatchesRender) {
    test::glContext().makeCurrent();
    runHarness(false, true);
}

TEST(ExportHarness, Es300InlinedMatchesRenderOnAnEsContext) {
    EsContext es;
    ASSERT_EQ(es.why(), "") << "no OpenGL ES 3.0 context from EGL";
    const std::string version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    ASSERT_EQ(version.rfind("OpenGL ES 3", 0), 0u) << version;
    std::printf("context: %s, %s\n", version.c_str(), reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
    runHarness(true, false);
}

TEST(ExportHarness, Es300UniformsMatchesRenderOnAnEsContext) {
    EsContext es;
    ASSERT_EQ(es.why(), "") << "no OpenGL ES 3.0 context from EGL";
    runHarness(true, true);
}

}  // namespace
}  // namespace primshade
