// The scene loader of every front-end (include/primshade/render/scene_source.hpp).
#include "primshade/render/scene_source.hpp"

#include <algorithm>
#include <optional>
#include <utility>

#include "primshade/core/error.hpp"
#include "primshade/geometry/animation.hpp"
#include "primshade/geometry/preprocess.hpp"
#include "primshade/geometry/shapes.hpp"

namespace primshade::render {

SceneUp parseSceneUp(std::string_view text, std::string_view setting) {
    if (text == "auto") {
        return SceneUp::Auto;
    }
    if (text == "y") {
        return SceneUp::Y;
    }
    if (text == "z") {
        return SceneUp::Z;
    }
    throw Error(std::string(setting) + ": \"" + std::string(text) + "\" is not one of auto, y, z");
}

SceneSource::SceneSource() : name_("the built-in scene"), still_(geometry::makeDefaultScene()) {
    framing_ = computeFraming();
}

SceneSource::SceneSource(geometry::Mesh mesh, std::string name) : name_(std::move(name)), still_(std::move(mesh)) {
    framing_ = computeFraming();
}

SceneSource::SceneSource(const std::vector<std::string>& files, const geometry::ImportOptions& options, SceneUp up,
                         const WarningSink& warnings)
    : files_(files), up_(up == SceneUp::Z ? UpAxis::Z : UpAxis::Y) {
    if (files.empty()) {
        name_ = "the built-in scene";
        still_ = geometry::makeDefaultScene();
        framing_ = computeFraming();
        return;
    }
    name_ = files.front();
    for (const std::string& file : files) {
        geometry::ImportReport report;
        imports_.push_back(geometry::importScene(file, options, &report));
        if (warnings) {
            for (const std::string& w : report.warnings) {
                warnings(w);
            }
        }
        fileUp_.push_back(up != SceneUp::Auto ? up_ : (report.up == geometry::FileUpAxis::Z ? UpAxis::Z : UpAxis::Y));
    }
    up_ = fileUp_.front();
    framing_ = computeFraming();  // once: an animation's bounds pose it many times
}

bool SceneSource::animated() const {
    return std::any_of(imports_.begin(), imports_.end(),
                       [](const geometry::SceneImport& f) { return f.scene.animated(); });
}

double SceneSource::duration() const {
    double d = 0;
    for (const geometry::SceneImport& f : imports_) {
        d = std::max(d, f.scene.duration);
    }
    return d;
}

geometry::Mesh SceneSource::meshAt(double time) const {
    if (imports_.empty()) {
        return still_;
    }
    geometry::Mesh out;
    for (std::size_t i = 0; i < imports_.size(); ++i) {
        const geometry::SceneImport& f = imports_[i];
        if (i == 0) {
            out = f.scene.animated() ? geometry::posePrepared(f.scene, time) : f.mesh;
        } else {
            // One object space, the first file's: a file with another up axis is turned to it.
            geometry::Mesh part = f.scene.animated() ? geometry::posePrepared(f.scene, time) : f.mesh;
            if (fileUp_[i] != up_) {
                geometry::turnZUpToYUp(part, up_ == UpAxis::Z);
            }
            geometry::appendMesh(out, part);
        }
    }
    if (imports_.size() > 1) {
        geometry::computeCurvature(out);  // κ normalised by the whole scene's R (SPEC §5)
        geometry::prepareMesh(out);       // attributes appendMesh cleared
    }
    return out;
}

BoundingSphere SceneSource::computeFraming() const {
    if (imports_.empty()) {
        return geometry::boundingSphere(still_);
    }
    std::optional<BoundingSphere> s;
    for (const geometry::SceneImport& f : imports_) {
        const BoundingSphere b =
            f.scene.animated() ? geometry::animationBounds(f.scene) : geometry::boundingSphere(f.mesh);
        s = s ? enclose(*s, b) : b;
    }
    return *s;
}

bool SceneSource::hasCamera() const { return !imports_.empty() && !imports_.front().scene.cameras.empty(); }

ViewParams SceneSource::cameraAt(double time, double aspect, const Mat4d& objectToWorld) const {
    if (!hasCamera()) {
        throw Error(name_ + ": the file has no camera");
    }
    ViewParams v = geometry::sceneCameraAt(imports_.front().scene, 0, time, aspect);
    v.eye = transformPoint(v.eye, objectToWorld);
    v.forward = normalized(transformDirection(v.forward, objectToWorld));
    v.up = transformDirection(v.up, objectToWorld);
    return v;
}

}  // namespace primshade::render
