// Not a CI fuzzer: Debian's Assimp fed directly from memory, with no extension and no
// header checks, as the 60 s probe did. It reproduces the library faults listed
// in docs/KNOWN_ISSUES.md (inputs in fuzz/known/assimp/) and shows what importMesh's
// allow-list keeps away:  build-fuzz/fuzz/probe_assimp fuzz/known/assimp/crash-32ddd721
#include <cstddef>
#include <cstdint>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Assimp::Importer importer;
    (void)importer.ReadFileFromMemory(data, size, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices, "");
    return 0;
}
