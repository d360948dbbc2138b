// Geometry benchmarks: prepareMesh (welding, normals, curvature, tangents) on ~250k
// triangles, and importMesh on a real file. Figures: docs/PERFORMANCE.md.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <filesystem>
#include <fstream>

#include "primshade/geometry/import.hpp"
#include "primshade/geometry/preprocess.hpp"
#include "primshade/geometry/shapes.hpp"

namespace {

// The mesh as an importer hands it over: positions, indices and (optionally) UVs only.
primshade::geometry::Mesh bare(primshade::geometry::Mesh m, bool keepUvs) {
    m.normals.clear();
    m.tangents.clear();
    m.curvature.clear();
    if (!keepUvs)
        m.uvs.clear();
    return m;
}

void runPrepare(benchmark::State& state, const primshade::geometry::Mesh& input) {
    for (auto _ : state) {
        state.PauseTiming();
        primshade::geometry::Mesh m = input;
        state.ResumeTiming();
        primshade::geometry::prepareMesh(m);
        benchmark::DoNotOptimize(m.curvature.data());
    }
    state.counters["triangles"] = static_cast<double>(input.triangleCount());
    state.counters["tri/s"] =
        benchmark::Counter(static_cast<double>(input.triangleCount()), benchmark::Counter::kIsIterationInvariantRate);
}

// 500 x 250 sphere: 249,000 triangles. No UVs: the curvature tangent field for everything.
void BM_PrepareSphere250k(benchmark::State& state) {
    static const primshade::geometry::Mesh input = bare(primshade::geometry::makeSphere(1.0, 500, 250), false);
    runPrepare(state, input);
}
BENCHMARK(BM_PrepareSphere250k)->Unit(benchmark::kMillisecond)->UseRealTime();

// 3900 x 32 torus knot: 249,600 triangles, with and without UVs.
void BM_PrepareKnot250k(benchmark::State& state) {
    static const primshade::geometry::Mesh input =
        bare(primshade::geometry::makeTorusKnot(2, 3, 1.0, 0.25, 3900, 32), false);
    runPrepare(state, input);
}
BENCHMARK(BM_PrepareKnot250k)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PrepareKnot250kWithUvs(benchmark::State& state) {
    static const primshade::geometry::Mesh input =
        bare(primshade::geometry::makeTorusKnot(2, 3, 1.0, 0.25, 3900, 32), true);
    runPrepare(state, input);
}
BENCHMARK(BM_PrepareKnot250kWithUvs)->Unit(benchmark::kMillisecond)->UseRealTime();

// The steps alone on the sphere (each builds its own welded topology).
void BM_StepNormals(benchmark::State& state) {
    static const primshade::geometry::Mesh input = bare(primshade::geometry::makeSphere(1.0, 500, 250), false);
    primshade::geometry::Mesh m = input;
    for (auto _ : state)
        primshade::geometry::computeNormals(m);
}
BENCHMARK(BM_StepNormals)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StepCurvature(benchmark::State& state) {
    static const primshade::geometry::Mesh input = bare(primshade::geometry::makeSphere(1.0, 500, 250), false);
    primshade::geometry::Mesh m = input;
    for (auto _ : state)
        primshade::geometry::computeCurvature(m);
}
BENCHMARK(BM_StepCurvature)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StepTangentField(benchmark::State& state) {
    static const primshade::geometry::Mesh input = [] {
        primshade::geometry::Mesh m = bare(primshade::geometry::makeSphere(1.0, 500, 250), false);
        primshade::geometry::computeNormals(m);
        return m;
    }();
    primshade::geometry::Mesh m = input;
    for (auto _ : state)
        primshade::geometry::computeTangents(m);
}
BENCHMARK(BM_StepTangentField)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_DefaultScene(benchmark::State& state) {
    for (auto _ : state)
        benchmark::DoNotOptimize(primshade::geometry::makeDefaultScene().curvature.data());
}
BENCHMARK(BM_DefaultScene)->Unit(benchmark::kMillisecond)->UseRealTime();

// Import of real files (Assimp + checks + prepareMesh), if assimp-testmodels is installed,
// with Assimp in its child process (the default) and in this process, so that the
// difference is the cost of the isolation (fork, pipe, copy).
void BM_Import(benchmark::State& state, const std::filesystem::path& path, bool isolate) {
    if (!std::filesystem::exists(path)) {
        state.SkipWithError("assimp-testmodels is not installed");
        return;
    }
    primshade::geometry::ImportOptions options;
    options.isolate = isolate;
    std::size_t tris = 0;
    for (auto _ : state) {
        primshade::geometry::Mesh m = primshade::geometry::importMesh(path, options);
        tris = m.triangleCount();
        benchmark::DoNotOptimize(m.positions.data());
    }
    state.counters["triangles"] = static_cast<double>(tris);
}

const std::filesystem::path kModels = "/usr/share/assimp/models";
BENCHMARK_CAPTURE(BM_Import, wuson_ply, kModels / "PLY/Wuson.ply", true)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Import, wuson_ply_in_process, kModels / "PLY/Wuson.ply", false)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Import, spider_obj, kModels / "OBJ/spider.obj", true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Import, spider_obj_in_process, kModels / "OBJ/spider.obj", false)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Import, duck_dae, kModels / "Collada/duck.dae", true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// A 249,600-triangle binary PLY (the torus knot, written here): the pipe carries ~10 MB.
const std::filesystem::path& largePly() {
    static const std::filesystem::path path = [] {
        const primshade::geometry::Mesh m = primshade::geometry::makeTorusKnot(2, 3, 1.0, 0.25, 3900, 32);
        std::filesystem::path p = std::filesystem::temp_directory_path() / "primshade_bench_knot.ply";
        std::ofstream out(p, std::ios::binary);
        out << "ply\nformat binary_little_endian 1.0\nelement vertex " << m.vertexCount()
            << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << m.triangleCount()
            << "\nproperty list uchar int vertex_indices\nend_header\n";
        out.write(reinterpret_cast<const char*>(m.positions.data()),
                  static_cast<std::streamsize>(m.positions.size() * sizeof(float)));
        for (std::size_t t = 0; t < m.triangleCount(); ++t) {
            const unsigned char three = 3;
            out.write(reinterpret_cast<const char*>(&three), 1);
            out.write(reinterpret_cast<const char*>(&m.indices[3 * t]), 3 * sizeof(std::uint32_t));
        }
        return p;
    }();
    return path;
}

void BM_ImportLargePly(benchmark::State& state) { BM_Import(state, largePly(), state.range(0) != 0); }
BENCHMARK(BM_ImportLargePly)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();  // 1 isolated, 0 in process

}  // namespace

BENCHMARK_MAIN();
