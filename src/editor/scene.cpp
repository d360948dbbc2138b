// The editor's scene: SceneSource (the loader of `primshade render`) posed at the
// timeline's time (include/primshade/editor/document.hpp, "scene").
#include <cmath>
#include <utility>

#include "primshade/editor/document.hpp"

#include "primshade/geometry/shapes.hpp"

namespace primshade::editor {

std::vector<std::string> builtinShapeNames() {
    return {"builtin:scene", "builtin:sphere", "builtin:torus", "builtin:knot"};
}

render::SceneSource loadScene(const std::vector<std::string>& sources) {
    if (sources.empty() || sources.front() == "builtin:scene") {
        return render::SceneSource();
    }
    const std::string& first = sources.front();
    if (first == "builtin:sphere") {
        return {geometry::makeSphere(1.0, 96, 48), first};
    }
    if (first == "builtin:torus") {
        return {geometry::makeTorus(1.0, 0.4, 128, 48), first};
    }
    if (first == "builtin:knot") {
        return {geometry::makeTorusKnot(2, 3, 1.5, 0.35, 512, 32), first};
    }
    return render::SceneSource(sources);
}

void Document::openMeshes(const std::vector<std::string>& sources) {
    auto scene = std::make_shared<const render::SceneSource>(loadScene(sources));  // throws: nothing changed
    mesh_ = std::make_shared<const geometry::Mesh>(scene->meshAt(timeline_.time()));
    posedTime_ = timeline_.time();
    framing_ = scene->framing();
    scene_ = std::move(scene);
    meshSources_ = sources;
    ++meshRevision_;
    view_.upZ = scene_->up() == render::UpAxis::Z;
    if (scene_->animated() && scene_->duration() > timeline_.endTime()) {
        timeline_.setRange(timeline_.firstFrame(), static_cast<int>(std::ceil(scene_->duration() * timeline_.fps())));
    }
    ++viewRevision_;
}

void Document::poseAtTimeline() const {
    if (scene_ && scene_->animated() && timeline_.time() != posedTime_) {
        mesh_ = std::make_shared<const geometry::Mesh>(scene_->meshAt(timeline_.time()));
        posedTime_ = timeline_.time();
        ++meshRevision_;
    }
}

const geometry::Mesh* Document::mesh() const {
    poseAtTimeline();
    return mesh_.get();
}

std::uint64_t Document::meshRevision() const {
    poseAtTimeline();
    return meshRevision_;
}

}  // namespace primshade::editor
