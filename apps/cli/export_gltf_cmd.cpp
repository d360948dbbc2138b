// `primshade export gltf`: the scene `primshade render` would draw, as a GLB for hosts
// without primshade (integrations/web): the same import, up axis, normals, tangents and
// κ (SceneSource::meshAt), the framing sphere and the up-axis turn (geometry/gltf.hpp).
#include <filesystem>
#include <iostream>

#include "apps/cli/commands.hpp"
#include "apps/cli/common.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/core/text.hpp"
#include "primshade/geometry/gltf.hpp"
#include "primshade/geometry/import.hpp"
#include "primshade/render/render.hpp"
#include "primshade/render/scene_source.hpp"

namespace primshade::cli {

namespace fs = std::filesystem;

int runExportGltf(const ExportGltfArgs& args) {
    const fs::path output = args.output;
    if (toLower(output.extension().string()) != ".glb") {
        throw UsageError("-o " + args.output + ": export gltf writes binary glTF: give a .glb name");
    }
    checkTime(args.time);
    const render::SceneSource input = openScene(args.meshes, args.up, args.creaseAngle, args.flat);
    const geometry::Mesh scene = input.meshAt(args.time);
    geometry::GltfSceneInfo info;
    info.framing = input.framing();
    info.objectToWorld = render::upAxisTransform(input.up());
    info.zUp = input.up() == render::UpAxis::Z;
    info.generator = "primshade " PRIMSHADE_VERSION;
    const std::string bytes = geometry::encodeGlb(scene, info);
    OutputSet outputs;
    outputs.write(output, [&](const fs::path& temporary) { writeFileAtomic(temporary, bytes); });
    outputs.commit();
    if (!args.quiet) {
        std::cout << "wrote " << output.string() << " (" << plural(scene.vertexCount(), "vertex", "vertices") << ", "
                  << plural(scene.triangleCount(), "triangle", "triangles") << ", κ and tangents per vertex)\n";
    }
    return 0;
}

}  // namespace primshade::cli
