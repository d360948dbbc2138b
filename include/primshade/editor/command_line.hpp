// The `primshade render` command line that renders what the editor's view shows, so that a
// view composed in the editor can be rendered in batch (the view's camera, pan, up axis,
// samples, smoothing and the timeline's time):
//
//   primshade render MESH... -s STYLE --size WxH --camera AZ,EL,D --pan X,Y,Z
//       [--fov F | --ortho] [--up y|z] [--samples N] [--no-smooth] [--no-normal-maps] [--time T] -o OUT
//
// D is in bounding-sphere radii, or `auto` while the view frames the scene (the same fit
// at the same --size). Numbers are written with the fewest digits that read back as the
// same double, so the command renders the view's pixels.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "primshade/core/camera.hpp"
#include "primshade/core/math.hpp"
#include "primshade/editor/document.hpp"

namespace primshade::editor {

struct RenderCommand {
    std::vector<std::string> meshes;  // mesh files; empty: the built-in scene
    std::string style;                // a style file or builtin:<preset>
    int width = 1280, height = 720;
    OrbitParams camera;      // distanceRadii absent: auto
    Vec3d pan{0, 0, 0};      // world units added to the orbit centre
    std::string up;          // "y", "z", or empty (the CLI's default)
    int samples = 1;         // --samples when not 1
    bool smooth = true;      // --no-smooth when off
    bool normalMaps = true;  // --no-normal-maps when off
    double time = 0;         // --time when not 0
    std::string output = "out.png";
};

// The command as one line for a POSIX shell (arguments quoted where they need it).
std::string renderCommandLine(const RenderCommand& command);

// `text` quoted for a POSIX shell where it needs it ('it'\''s'); plain words stay as they are.
std::string shellQuote(const std::string& text);

// The shortest decimal that reads back as `value` ("30", "0.1", "-2.5e-07").
std::string shortestNumber(double value);

// The command for the document at width x height, writing `output`: its mesh files
// (absolute) or the built-in scene, --up where the view's up axis is not the scene's own, its style file (absolute), or
// builtin:<name> when the style is that preset as it is. `warning` (may be null) is set when the command would not
// render what the view shows: the style has unsaved changes or no file, or the scene is a
// built-in shape that `primshade render` does not have (it is then left out, giving the
// built-in scene).
RenderCommand renderCommandFor(const Document& doc, int width, int height, const std::string& output,
                               std::string* warning = nullptr);

}  // namespace primshade::editor
