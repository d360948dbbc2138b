// `primshade export glsl`: a style as pasteable fragment-shader code (gl/export.hpp).
#include <filesystem>
#include <fstream>
#include <iostream>

#include "apps/cli/commands.hpp"
#include "apps/cli/common.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/gl/export.hpp"

namespace primshade::cli {

namespace fs = std::filesystem;

namespace {

void writeText(const fs::path& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary);
    f << text;
    f.close();
    if (!f) {
        throw Error(path.string() + ": cannot write");
    }
}

}  // namespace

int runExportGlsl(const ExportGlslArgs& args) {
    const fs::path output = args.output;
    const std::string ext = output.extension().string();
    if (ext != ".glsl" && ext != ".frag") {
        throw UsageError(output.string() + ": export glsl writes GLSL source (.glsl or .frag)");
    }
    fs::path json;
    if (args.uniforms) {
        json = args.json.empty() ? fs::path(output).replace_extension(".json") : fs::path(args.json);
        if (json.extension() != ".json") {
            throw UsageError("--json " + json.string() + ": the uniforms' description is a .json file");
        }
        std::error_code ec;
        if (fs::weakly_canonical(json, ec) == fs::weakly_canonical(output, ec)) {
            throw UsageError("--json " + json.string() + " is the output itself");
        }
    }
    const Style style = loadStyleArg(args.style);
    gl::GlslExportOptions options;
    options.dialect = args.es ? gl::GlslDialect::Es300 : gl::GlslDialect::Core450;
    options.uniforms = args.uniforms;
    options.smooth = !args.noSmooth;
    const gl::GlslExport exported = gl::exportGlsl(style, options);
    OutputSet outputs;
    outputs.write(output, [&](const fs::path& tmp) { writeText(tmp, exported.glsl); });
    if (args.uniforms) {
        outputs.write(json, [&](const fs::path& tmp) { writeText(tmp, exported.json); });
    }
    outputs.commit();
    for (const std::string& w : exported.warnings) {
        std::cerr << "primshade: warning: " << w << "\n";
    }
    if (!args.quiet) {
        std::cout << "wrote " << output.string() << (args.uniforms ? " and " + json.string() : std::string()) << " ("
                  << (args.es ? "GLSL ES 3.00" : "GLSL 4.50") << ", " << (args.uniforms ? "uniform blocks" : "inlined")
                  << ")\n";
        for (const gl::HostUniform& u : exported.hostUniforms) {
            std::cout << "  the host sets uniform " << u.type << " " << u.name << ": " << u.meaning << "\n";
        }
    }
    return 0;
}

}  // namespace primshade::cli
