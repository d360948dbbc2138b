// The Python module's meshes and scenes (bind_scene.cpp): primshade.Mesh (a prepared mesh,
// from numpy arrays or a built-in shape) and primshade.Scene (render::SceneSource: mesh
// files as `primshade render` reads them, posed at a time).
#pragma once

#include <memory>

#include <pybind11/pybind11.h>

#include "primshade/geometry/mesh.hpp"
#include "primshade/render/scene_source.hpp"

namespace primshade::python {

using MeshPtr = std::shared_ptr<geometry::Mesh>;
using ScenePtr = std::shared_ptr<render::SceneSource>;

// Registers Mesh, Scene, load_scene, default_scene, sphere, torus and torus_knot on `m`.
void bindScene(pybind11::module_& m);

}  // namespace primshade::python
