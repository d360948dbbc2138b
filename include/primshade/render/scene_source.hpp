// primshade::render's scene loader: the one way the CLI (`primshade render`), the editor
// and Python (`primshade.load`, `render(time=...)`) turn mesh files into the scene they
// render. Several files make one scene in one object space (the first file's up axis;
// a file with another is turned to it), κ is normalised over the whole scene (SPEC §5:
// by its bounding-sphere radius), animated files (node tracks, bones, morph targets) are
// posed at a time, the framing holds every pose, and the first file's camera can be
// looked through.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "primshade/core/camera.hpp"
#include "primshade/core/math.hpp"
#include "primshade/geometry/import.hpp"
#include "primshade/geometry/mesh.hpp"
#include "primshade/render/render.hpp"

namespace primshade::render {

// The up axis asked for: each file's own (Auto: what the file declares, Y when it says
// none), or every file read as Y up or Z up.
enum class SceneUp { Auto, Y, Z };

// "auto", "y" or "z" (as `--up` and Python's `up=` take it); else Error naming `setting`.
SceneUp parseSceneUp(std::string_view text, std::string_view setting = "up");

class SceneSource {
public:
    using WarningSink = std::function<void(const std::string&)>;

    // The built-in scene (makeDefaultScene: what `primshade render` shows without files).
    SceneSource();
    // One still mesh (a built-in shape, a mesh made in Python) named `name`, Y up. It is
    // used as given: prepare it first (prepareMesh).
    SceneSource(geometry::Mesh mesh, std::string name);
    // Imports every file with importScene (one child process each), in order; empty: the
    // built-in scene. `warnings` gets each file's ImportReport warnings as it is read
    // (null: dropped). Throws Error naming the file.
    explicit SceneSource(const std::vector<std::string>& files, const geometry::ImportOptions& options = {},
                         SceneUp up = SceneUp::Auto, const WarningSink& warnings = {});

    // The files, or {} for the built-in scene and a given mesh.
    const std::vector<std::string>& files() const { return files_; }
    // The first file's name, or the given mesh's ("the built-in scene" without files).
    const std::string& name() const { return name_; }

    // The scene's up axis: the first file's (later files are turned to it in meshAt).
    UpAxis up() const { return up_; }
    // A file has a node, skinning or morph animation: meshAt depends on the time.
    bool animated() const;
    // Seconds of the longest animation (0 when still).
    double duration() const;

    // The scene at `time` (seconds): animated files posed (posePrepared), still ones as
    // imported, appended in order; with several files κ is computed over the whole scene
    // and the attributes appendMesh cleared are prepared again.
    geometry::Mesh meshAt(double time) const;
    // The framing sphere (object space): over every pose of the animation (computed once,
    // when the scene is loaded).
    const BoundingSphere& framing() const { return framing_; }

    // Whether the first file has a camera (cameraAt).
    bool hasCamera() const;
    // The first file's first camera at `time` in world space (objectToWorld: the up axis
    // transform), for an image of `aspect`. Throws Error when that file has none.
    ViewParams cameraAt(double time, double aspect, const Mat4d& objectToWorld) const;

private:
    BoundingSphere computeFraming() const;

    std::vector<std::string> files_;
    std::string name_;
    std::vector<geometry::SceneImport> imports_;
    std::vector<UpAxis> fileUp_;  // per file
    UpAxis up_ = UpAxis::Y;
    geometry::Mesh still_;  // the built-in scene or the given mesh (no files)
    BoundingSphere framing_;
};

}  // namespace primshade::render
