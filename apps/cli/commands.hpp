// The CLI's commands, one file each (shade_cmd.cpp, render_cmd.cpp, plot_cmd.cpp,
// presets_cmd.cpp, export_gltf_cmd.cpp, submit_cmd.cpp; sequences: sequence_cmd.hpp).
// Each returns the exit code or throws (Error: 1, UsageError: 2).
#pragma once

#include "apps/cli/args.hpp"

namespace primshade::cli {

int runShade(const ShadeArgs& args);
int runRender(const RenderArgs& args);
// The settings of a render command line with every check of its options done (UsageError
// for misuse): what runRender starts from and what `submit slurm` checks before submitting.
render::RenderSettings checkedRenderSettings(const RenderArgs& args);
int runSubmitSlurm(const SubmitSlurmArgs& args);
int runValidate(const ValidateArgs& args);
int runPresets(const PresetsArgs& args);
int runPlot(const PlotArgs& args);
int runFit(const FitArgs& args);                // fit_cmd.cpp
int runBakeMatcap(const BakeMatcapArgs& args);  // bake_cmd.cpp
int runExportGlsl(const ExportGlslArgs& args);  // export_cmd.cpp
int runExportGltf(const ExportGltfArgs& args);
int runBakeXtoon(const BakeXtoonArgs& args);  // bake_xtoon_cmd.cpp

}  // namespace primshade::cli
