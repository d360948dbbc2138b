// `primshade render --frames A:B`: frame sequences and videos (sequence.cpp).
#pragma once

#include <string>
#include <vector>
#include "apps/cli/commands.hpp"

#include "primshade/core/style.hpp"
#include "primshade/geometry/import.hpp"
#include "primshade/geometry/mesh.hpp"
#include "primshade/render/render.hpp"

namespace primshade::cli {

// The meshes of the command line (the built-in scene when none), with what moves in them.
class SceneInput {
public:
    // Imports every file with importScene (one child process each), printing its warnings
    // on stderr. `up`: "auto" (each file's own up axis, Y when it says none), "y" or "z".
    explicit SceneInput(const std::vector<std::string>& meshes, const ImportOptions& options = {},
                        const std::string& up = "y");

    // The scene's up axis: the first file's (later files are turned to it in meshAt).
    UpAxis up() const { return up_; }

    bool animated() const;  // a file has a node, skinning or morph animation
    // The scene at `time` (seconds): animated files posed (posePrepared), still ones as
    // imported, appended in command-line order.
    Mesh meshAt(double time) const;
    // The framing sphere (object space): over every pose of the animation.
    BoundingSphere framing() const;
    // The first file's first camera at `time` in world space (objectToWorld: the up axis
    // transform), for an image of `aspect`. Throws Error when that file has none.
    ViewParams cameraAt(double time, double aspect, const Mat4d& objectToWorld) const;
    // Seconds of the longest animation.
    double duration() const;

private:
    std::vector<std::string> names_;
    std::vector<SceneImport> files_;
    std::vector<UpAxis> fileUp_;  // per file
    UpAxis up_ = UpAxis::Y;
    Mesh builtin_;
};

// The first file's camera at `time` for --camera-from-file (SceneInput::cameraAt), checked:
// Error (naming the file and the time) when it cannot be used, because its position or
// direction is not finite or the scene's framing sphere lies wholly outside its view (a
// render would be blank).
ViewParams fileCamera(const SceneInput& input, const std::vector<std::string>& meshes, double time, double aspect,
                      UpAxis up);

// UsageError for a sequence's misuse: a video or '#' pattern without --frames, a bad
// range or rate, --time with --frames, per-frame extras (--aov-dir, --gbuffer-out), a
// sequence name without '#'. Nothing to check without --frames and a plain output name.
void checkSequenceArgs(const RenderArgs& args);

// Renders frames A..B of args.frames with `settings` (time, turntable camera and light
// orbit per frame). Returns the exit code: 0, or 128 + the signal after SIGINT/SIGTERM.
int runRenderSequence(const RenderArgs& args, RenderSettings settings, const Style& style, const SceneInput& input);

}  // namespace primshade::cli
