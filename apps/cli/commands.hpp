// The CLI's commands, one file each (shade_cmd.cpp, render_cmd.cpp, plot_cmd.cpp,
// presets_cmd.cpp, export_gltf_cmd.cpp; sequences: sequence_cmd.hpp). Each returns the exit code or throws
// (Error: 1, UsageError: 2).
#pragma once

#include "apps/cli/args.hpp"

namespace primshade::cli {

int runShade(const ShadeArgs& args);
int runRender(const RenderArgs& args);
int runValidate(const ValidateArgs& args);
int runPresets(const PresetsArgs& args);
int runPlot(const PlotArgs& args);
int runExportGlsl(const ExportGlslArgs& args);  // export_cmd.cpp
int runExportGltf(const ExportGltfArgs& args);

}  // namespace primshade::cli
