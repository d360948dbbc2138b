// The 3D view (panels.hpp): the view image, rendered again when its ViewKey changed, with
// the view tools over it (tools.cpp); orbit, pan and zoom with the mouse, snap clicks; the
// status bar and the timeline strip under it.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "panels.hpp"
#include "primshade/core/error.hpp"
#include "primshade/editor/camera_control.hpp"
#include "primshade/editor/snap.hpp"
#include "primshade/gl/context.hpp"
#include "primshade/gl/window.hpp"

namespace primshade::editor_ui {

namespace {

// Whether a parameter of `layer` is keyed on depth or facing (the cursor's values matter).
bool keyedPerPixel(const Layer& layer) {
    for (const editor::ParamInfo& info : editor::paramInfos()) {
        const Curve* c = editor::layerParam(layer, info.id).curve();
        if (c != nullptr && isPerPixel(c->driver)) {
            return true;
        }
    }
    return false;
}

// The key of what the view shows now, at w x h pixels.
ViewKey currentKey(const editor::Document& doc, int w, int h) {
    ViewKey key;
    key.revision = doc.revision();
    key.viewRevision = doc.viewRevision();
    key.mesh = doc.meshRevision();
    key.width = w;
    key.height = h;
    // A new time moves viewRevision only for a style that changes with time (playback of a
    // static style draws nothing; Document::changeTimeline).
    key.camera = doc.viewport().camera;
    key.pan = doc.viewport().pan;
    return key;
}

void renderViewIfNeeded(EditorContext& ed, ViewPanelUi& ui, const EditorOptions& options, int w, int h) {
    editor::Document& doc = ed.doc;
    if (options.fixedViewSize) {
        w = options.fixedViewSize->first;
        h = options.fixedViewSize->second;
    }
    w = std::max(w, 16);
    h = std::max(h, 16);
    if (doc.mesh() == nullptr) {
        return;
    }
    if (ui.meshOnGpu != doc.meshRevision()) {
        try {
            ed.view.setMesh(*doc.mesh(), doc.framing());
        } catch (const Error& e) {
            ed.status.error(e.what());
        }
        ui.meshOnGpu = doc.meshRevision();
    }
    if (ed.status.redrawView) {
        ed.status.redrawView = false;
        ui.drawn.revision = ~0ull;
    }
    const ViewKey key = currentKey(doc, w, h);
    if (ui.drawn == key && !ui.edgesPending) {
        return;
    }
    const bool cameraMoved = ui.drawn.camera != key.camera || ui.drawn.pan != key.pan;
    ui.drawn = key;
    try {
        render::RenderSettings settings = editor::renderSettingsFor(doc, w, h);
        // Where the coverage pass is expensive (a CPU rasteriser that does not count it on the
        // CPU: gl::Renderer::coverageIsCheap), the G-buffer is rasterised with one coverage
        // sample while the camera moves (a drag, a wheel turn, the orbit benchmark), and the
        // first frame after it stops draws the anti-aliased silhouettes of `render` (the
        // same pixels as an export). Elsewhere every frame is anti-aliased.
        ui.edgesPending =
            cameraMoved && settings.coverageSamples > 1 && !ed.view.coverageIsCheap(settings.coverageSamples);
        if (ui.edgesPending) {
            settings.coverageSamples = 1;
            ed.status.wantFrames();
        }
        render::ViewOptions viewOptions;
        if (inspectingAovs(doc)) {  // sci mode u and I: the engine's AOVs at the view's size
            viewOptions.aovs = true;
            settings.samples = 1;
        }
        // Anchored lights (auto snap) solved for this camera (core/anchor.hpp).
        const FrameContext ctx =
            render::sceneFrameContext(render::sceneCamera(ed.view.objectSphere(), settings), settings);
        ui.lastFrame = ed.view.render(editor::withAnchorsSolved(doc.viewStyle(), ctx), settings, viewOptions);
        ++ui.frames;
    } catch (const Error& e) {
        ed.status.error(e.what());
    }
}

void snapAt(EditorContext& ed, int px, int py) {
    editor::Document& doc = ed.doc;
    const bool keep = ed.snap == SnapArm::Auto;
    ed.snap = SnapArm::Off;
    const image::GBuffer* g = ed.view.gbuffer();
    if (g == nullptr || px < 0 || py < 0 || px >= g->width || py >= g->height) {
        ed.status.error("snap: click on the model");
        return;
    }
    const std::size_t i =
        static_cast<std::size_t>(py) * static_cast<std::size_t>(g->width) + static_cast<std::size_t>(px);
    if (!(g->a[i] > 0.0f) || !g->hasPosition()) {
        ed.status.error("snap: there is no surface under the cursor");
        return;
    }
    try {
        const render::RenderSettings settings = editor::renderSettingsFor(doc, ed.view.width(), ed.view.height());
        const FrameContext ctx = render::sceneFrameContext(ed.view.camera(), settings);
        const Vec3d T = g->hasTangent() ? Vec3d{g->tx[i], g->ty[i], g->tz[i]} : Vec3d{0, 0, 0};
        const SnapResult r = editor::snapLayer(doc, doc.selected(), ctx, {g->px[i], g->py[i], g->pz[i]},
                                               {g->nx[i], g->ny[i], g->nz[i]}, T, keep);
        char buf[160];
        std::snprintf(buf, sizeof buf, "%s at (%.3f, %.3f, %.3f)%s", keep ? "auto snap" : "snapped", r.anchor.point[0],
                      r.anchor.point[1], r.anchor.point[2], r.solution.converged ? "" : " (closest direction found)");
        ed.status.info(buf);
    } catch (const Error& e) {
        ed.status.error(e.what());
    }
}

}  // namespace

void drawViewPanel(EditorContext& ed, ViewPanelUi& ui, const EditorOptions& options) {
    editor::Document& doc = ed.doc;
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + kPanelWidth, vp->WorkPos.y));
    ImGui::SetNextWindowSize(ImVec2(vp->WorkSize.x - kPanelWidth, vp->WorkSize.y));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
    ImGui::Begin("view", nullptr,
                 ImGuiWindowFlags_NoBackground | ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                     ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoScrollWithMouse);
    ImGui::PopStyleVar();
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const float statusHeight = ImGui::GetTextLineHeightWithSpacing() + 4;
    const int w = static_cast<int>(avail.x), h = static_cast<int>(avail.y - statusHeight - kTimelineHeight);
    ui.panelWidth = w, ui.panelHeight = h;
    renderViewIfNeeded(ed, ui, options, w, h);
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const ImVec2 size(static_cast<float>(std::max(w, 1)), static_cast<float>(std::max(h, 1)));
    ui.blit = {};  // this frame's, if any
    if (ed.view.texture() != 0) {
        // Shown at the size rendered (the benchmarks' fixed size may differ from the panel).
        const float sx =
            std::min(size.x / static_cast<float>(ed.view.width()), size.y / static_cast<float>(ed.view.height()));
        const float scale = options.fixedViewSize ? std::min(sx, 1.0f) : 1.0f;
        // The view is opaque (the checkerboard of a transparent background is in its pixels):
        // drawn without blending, on a window without a background of its own, so that a
        // software rasteriser fills those pixels once and reads none back.
        ImDrawList* draw = ImGui::GetWindowDrawList();
        const ImVec2 fbScale = ImGui::GetIO().DisplayFramebufferScale;
        if (scale == 1.0f && fbScale.x == 1.0f && fbScale.y == 1.0f && origin.x == std::floor(origin.x) &&
            origin.y == std::floor(origin.y)) {
            // One texel per pixel: copied into the window (gl::blitTextureToWindow), the same
            // pixels as the textured quad below without a fragment program for each of them.
            ui.blit = {ed.view.texture(), ed.view.width(), ed.view.height(), static_cast<int>(origin.x),
                       static_cast<int>(origin.y)};
            draw->AddCallback(
                [](const ImDrawList*, const ImDrawCmd* cmd) {
                    const auto& b = *static_cast<const ViewBlit*>(cmd->UserCallbackData);
                    const ImDrawData* data = ImGui::GetDrawData();
                    const float top = data->DisplayPos.y + data->DisplaySize.y;  // GL's y runs up
                    const ImVec4 c = cmd->ClipRect;
                    const int cx0 = static_cast<int>(c.x - data->DisplayPos.x);
                    const int cy0 = static_cast<int>(top - c.w);
                    gl::blitTextureToWindow(b.texture, b.width, b.height, b.x - static_cast<int>(data->DisplayPos.x),
                                            static_cast<int>(top) - b.y - b.height, cx0, cy0,
                                            static_cast<int>(c.z - c.x), static_cast<int>(c.w - c.y));
                },
                &ui.blit);
            ImGui::Dummy(ImVec2(static_cast<float>(ed.view.width()), static_cast<float>(ed.view.height())));
        } else {
            draw->AddCallback([](const ImDrawList*, const ImDrawCmd*) { gl::setBlending(false); }, nullptr);
            ImGui::Image(
                textureId(ed.view.texture()),
                ImVec2(static_cast<float>(ed.view.width()) * scale, static_cast<float>(ed.view.height()) * scale),
                ImVec2(0, 1), ImVec2(1, 0));
        }
        draw->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
        ImGui::SetCursorScreenPos(origin);
        // Anchored lights as pins (curves.cpp); hidden ones hollow where the G-buffer is at hand.
        const Style& style = doc.layerStyle();
        if (std::any_of(style.layers.begin(), style.layers.end(),
                        [](const Layer& L) { return L.enabled && L.light.anchor; })) {
            drawAnchorPins(style, ed.view.camera(), ed.view.objectToWorld(),
                           doc.viewport().samples == 1 ? ed.view.gbuffer() : nullptr, ed.view.width(), ed.view.height(),
                           origin, scale, doc.selected());
        }
        drawViewTools(ed, ui.tools, origin.x, origin.y, scale, ui.frames);
        // The camera, bottom left (View > Camera edits it and gives its render command line).
        const std::string camera = cameraSummary(ed);
        const ImVec2 at(origin.x + 8,
                        origin.y + static_cast<float>(ed.view.height()) * scale - ImGui::GetTextLineHeight() - 6);
        const ImVec2 extent = ImGui::CalcTextSize(camera.c_str());
        draw->AddRectFilled(ImVec2(at.x - 4, at.y - 2), ImVec2(at.x + extent.x + 4, at.y + extent.y + 2),
                            IM_COL32(22, 22, 26, 170), 3.0f);
        draw->AddText(at, IM_COL32(200, 200, 205, 255), camera.c_str());
    }
    ImGui::InvisibleButton(
        "view area", size,
        ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight | ImGuiButtonFlags_MouseButtonMiddle);
    const ImGuiIO& io = ImGui::GetIO();
    // The depth and facing under the cursor, for keys on those drivers (timeline.hpp).
    const int sel = doc.selected();
    const bool perPixel = sel >= 0 && sel < static_cast<int>(doc.layerStyle().layers.size()) &&
                          (keyedPerPixel(doc.layerStyle().layers[static_cast<std::size_t>(sel)]) || ed.anim.showCurves);
    if (perPixel && ImGui::IsItemHovered() && !ImGui::IsItemActive() &&
        (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f)) {
        const float s = options.fixedViewSize ? std::min(std::min(size.x / static_cast<float>(ed.view.width()),
                                                                  size.y / static_cast<float>(ed.view.height())),
                                                         1.0f)
                                              : 1.0f;
        if (const image::GBuffer* g = ed.view.gbuffer()) {
            if (auto sample =
                    editor::sampleCursor(*g, static_cast<int>((io.MousePos.x - origin.x) / s),
                                         static_cast<int>((io.MousePos.y - origin.y) / s), doc.style(), ed.frame)) {
                ed.anim.cursor = sample;
            }
        }
    }
    if (ed.snap != SnapArm::Off && ImGui::IsItemClicked(ImGuiMouseButton_Left)) {
        const float scale = options.fixedViewSize ? std::min(std::min(size.x / static_cast<float>(ed.view.width()),
                                                                      size.y / static_cast<float>(ed.view.height())),
                                                             1.0f)
                                                  : 1.0f;
        snapAt(ed, static_cast<int>((io.MousePos.x - origin.x) / scale),
               static_cast<int>((io.MousePos.y - origin.y) / scale));
    } else if (ImGui::IsItemActive() && (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f)) {
        if (ImGui::IsMouseDown(ImGuiMouseButton_Left) && !io.KeyShift) {
            editor::orbit(doc, io.MouseDelta.x, io.MouseDelta.y);
        } else {
            editor::pan(doc, ed.view.camera(), io.MouseDelta.x, io.MouseDelta.y, size.y);
        }
    }
    if (ImGui::IsItemHovered() && io.MouseWheel != 0.0f) {
        const double radius = std::max(ed.view.objectSphere().radius, 1e-9);
        editor::zoom(doc, io.MouseWheel, ed.view.camera().distance / radius);
    }
    if (ImGui::IsItemHovered() && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
        runCommand(ed, *ed.commands.find("view.frame-all"));
    }
    // Status bar.
    ImGui::SetCursorScreenPos(ImVec2(origin.x + 6, origin.y + size.y + 2));
    if (!ed.status.message.empty()) {
        ImGui::TextColored(ed.status.isError ? ImVec4(1.0f, 0.35f, 0.3f, 1.0f) : ImVec4(0.7f, 0.9f, 0.7f, 1.0f), "%s",
                           ed.status.message.c_str());
        ImGui::SameLine();
    }
    if (perPixel && ed.anim.cursor) {
        ImGui::TextDisabled("depth %.3f, facing %.3f  |", ed.anim.cursor->depth, ed.anim.cursor->facing);
        ImGui::SameLine();
    }
    ImGui::TextDisabled("drag: orbit, right drag: pan, wheel: zoom, F: frame all, H: help  |  %s, %dx%d, %s",
                        ui.lastFrame.path.c_str(), ed.view.width(), ed.view.height(), ed.view.rendererName().c_str());
    // The timeline strip under the status line (timeline.cpp).
    ImGui::SetCursorScreenPos(ImVec2(origin.x + 6, origin.y + size.y + statusHeight + 2));
    drawTimeline(doc, ed.anim, size.x - 12);
    ImGui::End();
}

}  // namespace primshade::editor_ui
