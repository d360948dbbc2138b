// primshade.Mesh and primshade.Scene (python/src/bind_scene.hpp).
#include "python/src/bind_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "primshade/core/error.hpp"
#include "primshade/geometry/preprocess.hpp"
#include "primshade/geometry/shapes.hpp"
#include "python/src/arrays.hpp"

namespace primshade::python {

namespace {

namespace fs = std::filesystem;
using namespace pybind11::literals;

MeshPtr meshFromArrays(const py::object& positions, const py::object& indices, const py::object& normals) {
    const auto p = FloatArray::ensure(positions);
    if (!p || p.ndim() != 2 || p.shape(1) != 3) {
        throw py::value_error("positions: expected an array of shape (N, 3)");
    }
    const auto i = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(indices);
    if (!i || i.ndim() != 2 || i.shape(1) != 3) {
        throw py::value_error("triangles: expected an integer array of shape (M, 3)");
    }
    auto mesh = std::make_shared<geometry::Mesh>();
    mesh->positions.assign(p.data(), p.data() + p.size());
    const auto vertices = static_cast<std::int64_t>(p.shape(0));
    mesh->indices.reserve(static_cast<std::size_t>(i.size()));
    for (py::ssize_t k = 0; k < i.size(); ++k) {
        const std::int64_t v = i.data()[k];
        if (v < 0 || v >= vertices) {
            throw Error("mesh: triangle index " + std::to_string(v) + " is outside [0, " + std::to_string(vertices) +
                        ")");
        }
        mesh->indices.push_back(static_cast<std::uint32_t>(v));
    }
    if (!normals.is_none()) {
        const auto n = FloatArray::ensure(normals);
        if (!n || n.ndim() != 2 || n.shape(0) != p.shape(0) || n.shape(1) != 3) {
            throw py::value_error("normals: expected an array of shape (N, 3) like positions");
        }
        mesh->normals.assign(n.data(), n.data() + n.size());
    }
    geometry::validateMesh(*mesh, "mesh");
    {
        py::gil_scoped_release release;
        geometry::prepareMesh(*mesh);
    }
    return mesh;
}

// `primshade render MESH...`'s loader: each file's own up axis (up="auto") or all read as
// y or z, one object space, κ over the whole scene, the files' animation.
ScenePtr loadScene(const std::vector<fs::path>& paths, const std::string& up) {
    if (paths.empty()) {
        throw py::value_error("load: give at least one mesh file");
    }
    render::SceneUp axis = render::SceneUp::Auto;
    try {
        axis = render::parseSceneUp(up);
    } catch (const Error& e) {
        throw py::value_error(e.what());
    }
    std::vector<std::string> files;
    files.reserve(paths.size());
    for (const fs::path& p : paths) {
        files.push_back(p.string());
    }
    py::gil_scoped_release release;
    return std::make_shared<render::SceneSource>(files, geometry::ImportOptions{}, axis);
}

py::tuple sphereTuple(const BoundingSphere& b) {
    return py::make_tuple(py::make_tuple(b.center[0], b.center[1], b.center[2]), b.radius);
}

// A copy of a per-vertex attribute as rows of `width` values.
py::array_t<float> vertexArray(const std::vector<float>& v, py::ssize_t width) {
    py::array_t<float> a({static_cast<py::ssize_t>(v.size()) / width, width});
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
}

}  // namespace

void bindScene(py::module_& m) {
    py::class_<geometry::Mesh, MeshPtr>(m, "Mesh", R"(A prepared triangle mesh for render (object space, +Y up).

Mesh(positions, triangles, normals=None): positions N x 3, triangles M x 3 vertex indices
(counter-clockwise front faces), optional normals N x 3. Checked (Error) and prepared as an
imported mesh: normals where missing or unusable, tangents, curvature (SPEC §5). Read-only;
the properties return copies.)")
        .def(py::init(&meshFromArrays), "positions"_a, "triangles"_a, "normals"_a = py::none())
        .def_property_readonly("vertex_count", &geometry::Mesh::vertexCount)
        .def_property_readonly("triangle_count", &geometry::Mesh::triangleCount)
        .def_property_readonly("positions", [](const geometry::Mesh& mm) { return vertexArray(mm.positions, 3); })
        .def_property_readonly("normals", [](const geometry::Mesh& mm) { return vertexArray(mm.normals, 3); })
        .def_property_readonly("tangents", [](const geometry::Mesh& mm) { return vertexArray(mm.tangents, 3); })
        .def_property_readonly("curvature",
                               [](const geometry::Mesh& mm) {
                                   py::array_t<float> a(static_cast<py::ssize_t>(mm.curvature.size()));
                                   std::copy(mm.curvature.begin(), mm.curvature.end(), a.mutable_data());
                                   return a;
                               })
        .def_property_readonly(
            "triangles",
            [](const geometry::Mesh& mm) {
                py::array_t<std::uint32_t> a({static_cast<py::ssize_t>(mm.triangleCount()), py::ssize_t{3}});
                std::copy(mm.indices.begin(), mm.indices.end(), a.mutable_data());
                return a;
            })
        .def_property_readonly("bounding_sphere", [](const geometry::Mesh& mm) {
            const BoundingSphere b = geometry::boundingSphere(mm);
            return py::make_tuple(py::make_tuple(b.center[0], b.center[1], b.center[2]), b.radius);
        });
    py::class_<render::SceneSource, ScenePtr>(
        m, "Scene",
        R"(Mesh files as `primshade render MESH...` reads them (render::SceneSource).

load_scene(paths, up): each file's own up axis (up="auto": what the file declares, Y when
it says none) or every file read as "y" or "z"; the files in one object space (the first
file's; later files turned to it); curvature over the whole scene (SPEC §5); the files'
animation (node tracks, bones, morph targets), posed by render(time=...) and mesh_at.)")
        .def_property_readonly("files", &render::SceneSource::files)
        .def_property_readonly("up",
                               [](const render::SceneSource& sc) { return sc.up() == render::UpAxis::Z ? "z" : "y"; })
        .def_property_readonly("animated", &render::SceneSource::animated)
        .def_property_readonly("duration", &render::SceneSource::duration)
        .def_property_readonly("has_camera", &render::SceneSource::hasCamera)
        .def_property_readonly("framing", [](const render::SceneSource& sc) { return sphereTuple(sc.framing()); })
        .def(
            "mesh_at",
            [](const render::SceneSource& sc, double time) {
                if (!std::isfinite(time)) {
                    throw py::value_error("time must be a finite number of seconds");
                }
                py::gil_scoped_release release;
                return std::make_shared<geometry::Mesh>(sc.meshAt(time));
            },
            "time"_a = 0.0);
    m.def("load_scene", &loadScene, "paths"_a, "up"_a = "auto");
    m.def("default_scene", [] {
        py::gil_scoped_release release;
        return std::make_shared<geometry::Mesh>(geometry::makeDefaultScene());
    });
    m.def(
        "sphere",
        [](double radius, int segments, int rings) {
            return std::make_shared<geometry::Mesh>(geometry::makeSphere(radius, segments, rings));
        },
        "radius"_a, "segments"_a, "rings"_a);
    m.def(
        "torus",
        [](double major, double minor, int majorSegments, int minorSegments) {
            return std::make_shared<geometry::Mesh>(geometry::makeTorus(major, minor, majorSegments, minorSegments));
        },
        "major_radius"_a, "minor_radius"_a, "major_segments"_a, "minor_segments"_a);
    m.def(
        "torus_knot",
        [](int p, int q, double radius, double tube, int segments, int tubeSegments) {
            return std::make_shared<geometry::Mesh>(
                geometry::makeTorusKnot(p, q, radius, tube, segments, tubeSegments));
        },
        "p"_a, "q"_a, "radius"_a, "tube_radius"_a, "segments"_a, "tube_segments"_a);
}

}  // namespace primshade::python
