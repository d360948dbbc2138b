// `primshade render --frames A:B`: frame sequences and videos (sequence_cmd.cpp), called
// by render_cmd.cpp. Includes only the leaf args.hpp and gl_startup.hpp: no circle between
// the commands.
#pragma once

#include "apps/cli/args.hpp"
#include "apps/cli/gl_startup.hpp"

#include "primshade/core/style.hpp"
#include "primshade/render/render.hpp"
#include "primshade/render/scene_source.hpp"

namespace primshade::cli {

// The first file's camera at `time` for --camera-from-file (SceneSource::cameraAt),
// checked: Error (naming the file and the time) when it cannot be used, because its
// position or direction is not finite or the scene's framing sphere lies wholly outside
// its view (a render would be blank).
ViewParams fileCamera(const render::SceneSource& input, double time, double aspect, render::UpAxis up);

// UsageError for a sequence's misuse: a video or '#' pattern without --frames, a bad
// range or rate, --time with --frames, per-frame extras (--aov-dir, --gbuffer-out), a
// sequence name without '#', --shard or --skip-existing without image frames, a shard
// that would be empty. Nothing to check without --frames and a plain output name.
void checkSequenceArgs(const RenderArgs& args);

// Renders frames A..B of args.frames (or of its --shard) with `settings` (a sequence's:
// RenderSettings::sequence, its band size; time, turntable camera and light orbit per
// frame) and the renderer `gl` started beside the import, less the frames already there
// with --skip-existing. Returns the exit code: 0, or 128 + the signal after SIGINT/SIGTERM.
int runRenderSequence(const RenderArgs& args, render::RenderSettings settings, const Style& style,
                      const render::SceneSource& input, GlStartup& gl);

}  // namespace primshade::cli
