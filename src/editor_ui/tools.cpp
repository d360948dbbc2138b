// The view tools (panels.hpp): the BADF window ("show badf", "badf fs"), the wireframe
// overlay and the light gizmos ("draw opt") and the inspection ("sci") mode. Each is
// computed when what it shows changed, never while the editor is idle: the BADF grids
// when the style or the selection changed, the wireframe when the camera, size or mesh
// changed, the inspection image when the view was drawn again.
#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "panels.hpp"
#include "primshade/core/error.hpp"
#include "primshade/editor/badf.hpp"
#include "primshade/editor/gizmo.hpp"
#include "primshade/editor/inspect.hpp"
#include "primshade/gl/overlay.hpp"

namespace primshade::editor_ui {

using editor::InspectChannel;

namespace {

ImU32 colourOf(const std::array<unsigned char, 3>& c, int alpha = 255) { return IM_COL32(c[0], c[1], c[2], alpha); }

}  // namespace

bool inspecting(const editor::Document& doc) { return doc.viewport().inspect != InspectChannel::None; }

bool inspectingAovs(const editor::Document& doc) {
    return doc.viewport().inspect == InspectChannel::Angle || doc.viewport().inspect == InspectChannel::Intensity;
}

bool showTool(editor::Document& doc, const std::string& what) {
    editor::ViewportSettings v = doc.viewport();
    if (what == "badf" || what == "badf-fs") {
        v.showBadf = true;
        v.badfFullscreen = what == "badf-fs";
    } else if (what == "wireframe") {
        v.wireframe = true;
    } else if (what == "no-gizmos") {
        v.lightGizmos = false;
    } else if (what == "sci-n") {
        v.inspect = InspectChannel::Normal;
    } else if (what == "sci-k") {
        v.inspect = InspectChannel::Curvature;
    } else if (what == "sci-u") {
        v.inspect = InspectChannel::Angle;
    } else if (what == "sci-i") {
        v.inspect = InspectChannel::Intensity;
    } else if (what == "sci-a") {
        v.inspect = InspectChannel::Albedo;
    } else {
        return false;
    }
    doc.setViewport(v);
    return true;
}

void drawViewToolsMenu(EditorContext& ed) {
    editor::Document& doc = ed.doc;
    ImGui::Separator();
    const editor::ViewportSettings& v = doc.viewport();
    commandItem(ed, "view.wireframe");
    commandItem(ed, "view.gizmos");
    commandItem(ed, "view.badf");
    if (ImGui::MenuItem("Sphere grid full window (badf fs)", nullptr, v.badfFullscreen)) {
        doc.changeViewport([](editor::ViewportSettings& w) {
            w.badfFullscreen = !w.badfFullscreen;
            w.showBadf = w.showBadf || w.badfFullscreen;
        });
    }
    if (ImGui::BeginMenu("Inspect (sci mode)")) {
        for (const InspectChannel c : {InspectChannel::None, InspectChannel::Normal, InspectChannel::Curvature,
                                       InspectChannel::Angle, InspectChannel::Intensity, InspectChannel::Albedo}) {
            if (ImGui::MenuItem(editor::inspectChannelName(c), nullptr, v.inspect == c)) {
                doc.changeViewport([c](editor::ViewportSettings& w) { w.inspect = c; });
            }
        }
        ImGui::EndMenu();
    }
}

namespace {

void drawViewToolbar(editor::Document& doc, float x, float y) {
    editor::ViewportSettings v = doc.viewport();  // the boxes' edits, set at the end
    // The items on channel 1, their backdrop (sized once they are laid out) on channel 0.
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->ChannelsSplit(2);
    dl->ChannelsSetCurrent(1);
    ImGui::SetCursorScreenPos(ImVec2(x + 8, y + 6));
    ImGui::BeginGroup();
    ImGui::PushStyleColor(ImGuiCol_FrameBg, ImVec4(0.32f, 0.32f, 0.38f, 1.0f));
    ImGui::PushStyleVar(ImGuiStyleVar_FramePadding, ImVec2(3, 2));
    ImGui::Checkbox("wireframe", &v.wireframe);
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("draw opt: the mesh's triangle edges over the view (W).");
    }
    ImGui::SameLine();
    ImGui::Checkbox("gizmos", &v.lightGizmos);
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "draw opt: each layer's light as a handle; drag a handle to turn that light (G).\n"
            "Solid: the light is in front of the model; hollow: behind it.");
    }
    ImGui::SameLine();
    ImGui::Checkbox("sphere grid", &v.showBadf);
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "\"show badf\": the style on spheres, the light turned across the rows, the view across\n"
            "the columns (B).");
    }
    ImGui::SameLine();
    if (ImGui::Checkbox("full window", &v.badfFullscreen)) {
        v.showBadf = v.showBadf || v.badfFullscreen;
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("\"badf fs\": the sphere grids over the whole window.");
    }
    ImGui::SameLine();
    ImGui::TextUnformatted("inspect");
    ImGui::SameLine();
    int channel = static_cast<int>(v.inspect);
    ImGui::SetNextItemWidth(190);
    if (ImGui::Combo("##sci", &channel,
                     "off\0n (normal)\0κ (curvature)\0u (selected layer)\0I (selected layer)\0a (albedo)\0")) {
        v.inspect = static_cast<InspectChannel>(channel);
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "\"sci mode\": the view in false colour, with a colour bar and the value under the cursor (I).\n"
            "n: the normal as RGB; κ: the curvature the layers see; u and I: the selected layer's\n"
            "angle from its centre and its intensity; a: the model's own colour (textures, vertex colours).");
    }
    ImGui::PopStyleVar();
    ImGui::PopStyleColor();
    ImGui::EndGroup();
    dl->ChannelsSetCurrent(0);
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    dl->AddRectFilled(ImVec2(a.x - 5, a.y - 3), ImVec2(b.x + 5, b.y + 3), IM_COL32(22, 22, 26, 200), 4.0f);
    dl->ChannelsMerge();
    doc.setViewport(v);  // the view revision moves only when a box changed
}

}  // namespace

void drawViewTools(EditorContext& ed, ViewToolsUi& t, float x0, float y0, float scale, int viewFrame) {
    editor::Document& doc = ed.doc;
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const float w = static_cast<float>(ed.view.width()) * scale, h = static_cast<float>(ed.view.height()) * scale;
    const ImVec2 p0(x0, y0), p1(x0 + w, y0 + h);
    const int sel = doc.selected();

    // sci mode: the false-colour image over the shaded one.
    if (inspecting(doc) && ed.view.texture() != 0) {
        if (t.inspectFrame != viewFrame || t.inspectChannel != doc.viewport().inspect || t.inspectLayer != sel) {
            if (const image::GBuffer* g = ed.view.gbuffer()) {
                // u and I are the top-level style's AOVs (SPEC §4c): none while a material style is edited.
                const bool topLevel = doc.editedMaterial() < 0;
                t.inspection =
                    editor::inspect(doc.viewport().inspect, *g, ed.view.shaded(), ed.view.frame(), topLevel ? sel : -1);
                if (!topLevel && inspectingAovs(doc)) {
                    t.inspection.note = "u and I show the default style's layers: select no material to inspect them";
                }
                if (!t.inspectTexture) {
                    t.inspectTexture = std::make_unique<gl::Texture>(ed.gl);
                }
                t.inspectTexture->upload(t.inspection.rgba.data(), t.inspection.width, t.inspection.height, false);
            }
            t.inspectFrame = viewFrame;
            t.inspectChannel = doc.viewport().inspect;
            t.inspectLayer = sel;
        }
        if (t.inspectTexture && t.inspectTexture->name() != 0) {
            dl->AddImage(textureId(t.inspectTexture->name()), p0, p1, ImVec2(0, 0), ImVec2(1, 1));
        }
    }

    // draw opt: the wireframe, rendered again when the camera, the size or the mesh changed.
    if (doc.viewport().wireframe && doc.mesh() != nullptr && ed.view.texture() != 0) {
        try {
            if (!t.wire) {
                t.wire = std::make_unique<gl::WireframeOverlay>(ed.gl);
            }
            if (t.wireMesh != doc.meshRevision()) {
                t.wire->setMesh(*doc.mesh());
                t.wireMesh = doc.meshRevision();
                t.wireW = 0;
            }
            const Camera& cam = ed.view.camera();
            const Mat4d proj = cam.projectionMatrix();
            if (t.wireW != ed.view.width() || t.wireH != ed.view.height() || t.wireView != cam.worldToCamera ||
                t.wireProjection != proj) {
                const float colour[4] = {0.05f, 0.05f, 0.08f, 0.55f};
                t.wire->render(cam, ed.view.objectToWorld(), ed.view.width(), ed.view.height(), colour);
                t.wireW = ed.view.width();
                t.wireH = ed.view.height();
                t.wireView = cam.worldToCamera;
                t.wireProjection = proj;
            }
            dl->AddImage(textureId(t.wire->texture()), p0, p1, ImVec2(0, 1), ImVec2(1, 0));
        } catch (const Error& e) {
            doc.changeViewport([](editor::ViewportSettings& v) { v.wireframe = false; });
            ed.status.error(e.what());
        }
    }

    // sci mode: the colour bar and the value under the cursor.
    if (inspecting(doc) && t.inspectTexture) {
        const editor::Inspection& in = t.inspection;
        const ImVec2 box0(p1.x - 250, p1.y - 78), box1(p1.x - 10, p1.y - 10);
        dl->AddRectFilled(box0, box1, IM_COL32(20, 20, 24, 220), 4.0f);
        const float bx0 = box0.x + 10, bx1 = box1.x - 10, by0 = box0.y + 24, by1 = box0.y + 40;
        if (in.channel == InspectChannel::Albedo) {
            dl->AddText(ImVec2(bx0, box0.y + 6), IM_COL32(230, 230, 230, 255), "a: the model's own colour");
            dl->AddText(ImVec2(bx0, by0), IM_COL32(200, 200, 200, 255), "linear RGB, shown sRGB-encoded");
        } else if (in.bar.map == editor::Colormap::Normal) {
            dl->AddText(ImVec2(bx0, box0.y + 6), IM_COL32(230, 230, 230, 255), "n: x y z in [-1, 1] as R G B");
            const ImU32 cols[3] = {IM_COL32(255, 128, 128, 255), IM_COL32(128, 255, 128, 255),
                                   IM_COL32(128, 128, 255, 255)};
            const char* names[3] = {"+x", "+y", "+z"};
            for (int i = 0; i < 3; ++i) {
                const float cx = bx0 + 10 + 70.0f * static_cast<float>(i);
                dl->AddRectFilled(ImVec2(cx, by0), ImVec2(cx + 16, by1), cols[i]);
                dl->AddText(ImVec2(cx + 20, by0), IM_COL32(230, 230, 230, 255), names[i]);
            }
        } else {
            dl->AddText(ImVec2(bx0, box0.y + 6), IM_COL32(230, 230, 230, 255), editor::inspectChannelName(in.channel));
            const int steps = 48;
            for (int i = 0; i < steps; ++i) {
                const float a = bx0 + (bx1 - bx0) * static_cast<float>(i) / steps;
                const float b = bx0 + (bx1 - bx0) * static_cast<float>(i + 1) / steps;
                dl->AddRectFilled(ImVec2(a, by0), ImVec2(b + 0.5f, by1),
                                  colourOf(editor::falseColour(in.bar.map, (i + 0.5) / steps)));
            }
            char lo[32], hi[32];
            std::snprintf(lo, sizeof lo, "%.3g%s", in.bar.lo, in.bar.unit.c_str());
            std::snprintf(hi, sizeof hi, "%.3g%s", in.bar.hi, in.bar.unit.c_str());
            dl->AddText(ImVec2(bx0, by1 + 2), IM_COL32(200, 200, 200, 255), lo);
            dl->AddText(ImVec2(bx1 - ImGui::CalcTextSize(hi).x, by1 + 2), IM_COL32(200, 200, 200, 255), hi);
        }
        const ImVec2 m = ImGui::GetIO().MousePos;
        std::string value = in.note;
        if (value.empty() && m.x >= p0.x && m.y >= p0.y && m.x < p1.x && m.y < p1.y) {
            const int px = static_cast<int>((m.x - p0.x) / scale), py = static_cast<int>((m.y - p0.y) / scale);
            value = editor::valueAt(in, px, py);
            if (!value.empty() && in.bar.map != editor::Colormap::Normal) {
                const float v = in.values[static_cast<std::size_t>(py) * static_cast<std::size_t>(in.width) +
                                          static_cast<std::size_t>(px)];
                const float mx = bx0 + (bx1 - bx0) * static_cast<float>(editor::barPosition(in.bar, v));
                dl->AddTriangleFilled(ImVec2(mx, by0), ImVec2(mx - 5, by0 - 7), ImVec2(mx + 5, by0 - 7),
                                      IM_COL32(255, 255, 255, 255));
            }
        }
        if (!value.empty()) {
            const ImVec2 ts = ImGui::CalcTextSize(value.c_str());
            dl->AddRectFilled(ImVec2(box0.x, box0.y - ts.y - 10), ImVec2(box0.x + ts.x + 12, box0.y - 4),
                              IM_COL32(20, 20, 24, 220), 4.0f);
            dl->AddText(ImVec2(box0.x + 6, box0.y - ts.y - 7), IM_COL32(255, 255, 255, 255), value.c_str());
        }
    }

    // draw opt: the light gizmos (buttons before the view area, so they get the clicks).
    if (doc.viewport().lightGizmos && ed.view.texture() != 0 && !inspecting(doc)) {
        const editor::GizmoFrame f = editor::gizmoFrame(ed.view.camera(), ed.view.objectToWorld(),
                                                        ed.view.objectSphere(), ed.view.width(), ed.view.height());
        const auto toScreen = [&](double px, double py) {
            return ImVec2(x0 + static_cast<float>(px) * scale, y0 + static_cast<float>(py) * scale);
        };
        const ImVec2 c = toScreen(f.cx, f.cy);
        const float r = static_cast<float>(f.radius) * scale;
        const bool anyActive = t.dragging >= 0;
        dl->AddCircle(c, r, IM_COL32(255, 255, 255, anyActive ? 140 : 50), 96, 1.0f);
        const auto& layers = ed.view.frame().layers;
        std::vector<ImVec2> labelled;  // handles already labelled: labels of coinciding ones stack
        for (const LayerUniforms& L : layers) {
            const int i = L.sourceIndex;
            if (i < 0 || i >= static_cast<int>(doc.layerStyle().layers.size())) {
                continue;
            }
            const Vec3d l{L.light[0], L.light[1], L.light[2]};
            const auto hp = editor::gizmoHandle(f, l);
            const ImVec2 hpos = toScreen(hp[0], hp[1]);
            const bool front = l[2] >= 0;
            const bool selected = i == sel;
            const float hr = selected ? 8.0f : 6.0f;
            const Color& lc = doc.layerStyle().layers[static_cast<std::size_t>(i)].light.color;
            const auto byte = [](double v) { return static_cast<int>(std::lround(255.0 * std::clamp(v, 0.0, 1.0))); };
            const ImU32 fill = IM_COL32(byte(lc.r), byte(lc.g), byte(lc.b), 255);
            // The light's rays: a short arrow from the handle toward the model.
            const float dx = c.x - hpos.x, dy = c.y - hpos.y;
            const float len = std::sqrt(dx * dx + dy * dy);
            if (len > 1e-3f) {
                const float ux = dx / len, uy = dy / len, a = std::min(22.0f, len);
                const ImVec2 tip(hpos.x + ux * (hr + a), hpos.y + uy * (hr + a));
                dl->AddLine(ImVec2(hpos.x + ux * hr, hpos.y + uy * hr), tip, IM_COL32(0, 0, 0, 200), 3.0f);
                dl->AddLine(ImVec2(hpos.x + ux * hr, hpos.y + uy * hr), tip, fill, 1.5f);
                dl->AddTriangleFilled(tip, ImVec2(tip.x - ux * 7 - uy * 4, tip.y - uy * 7 + ux * 4),
                                      ImVec2(tip.x - ux * 7 + uy * 4, tip.y - uy * 7 - ux * 4), fill);
            }
            if (front) {
                dl->AddCircleFilled(hpos, hr, fill);
            }
            dl->AddCircle(hpos, hr, selected ? IM_COL32(255, 200, 40, 255) : IM_COL32(0, 0, 0, 220), 0,
                          selected ? 2.5f : 1.5f);
            const std::string& name = doc.layerStyle().layers[static_cast<std::size_t>(i)].name;
            float labelY = hpos.y - hr - 10;
            for (const ImVec2& o : labelled) {
                if (std::abs(o.x - hpos.x) < 40 && std::abs(o.y - hpos.y) < 10) {
                    labelY += ImGui::GetTextLineHeight();
                }
            }
            labelled.push_back(hpos);
            dl->AddText(ImVec2(hpos.x + hr + 4, labelY + 1), IM_COL32(0, 0, 0, 200), name.c_str());
            dl->AddText(ImVec2(hpos.x + hr + 3, labelY),
                        selected ? IM_COL32(255, 220, 120, 255) : IM_COL32(230, 230, 230, 200), name.c_str());
            ImGui::PushID(i);
            ImGui::SetCursorScreenPos(ImVec2(hpos.x - hr - 2, hpos.y - hr - 2));
            ImGui::InvisibleButton("gizmo", ImVec2(2 * hr + 4, 2 * hr + 4));
            if (ImGui::IsItemHovered() && t.dragging < 0) {
                ImGui::SetTooltip("%s: drag to turn this light (%s)", name.c_str(),
                                  front ? "in front of the model" : "behind the model");
            }
            if (ImGui::IsItemActivated()) {
                t.dragging = i;
                t.dragFront = front;
                doc.select(i);  // before the interaction begins: undo keeps the handle's layer selected
            }
            const ImGuiIO& io = ImGui::GetIO();
            const bool moved =
                ImGui::IsItemActive() && t.dragging == i && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0);
            trackInteraction(doc, "light direction (gizmo)", moved, [&] {
                const Vec3d dir =
                    editor::gizmoDirection(f, (io.MousePos.x - x0) / scale, (io.MousePos.y - y0) / scale, t.dragFront);
                const render::RenderSettings settings =
                    editor::renderSettingsFor(doc, ed.view.width(), ed.view.height());
                editor::setLightFromView(doc, i, dir, render::sceneFrameContext(ed.view.camera(), settings));
            });
            if (ImGui::IsItemDeactivated() && t.dragging == i) {
                t.dragging = -1;
            }
            ImGui::PopID();
        }
    }
    drawViewToolbar(doc, x0, y0);
    ImGui::SetCursorScreenPos(p0);
}

void drawBadfWindow(EditorContext& ed, ViewToolsUi& t) {
    editor::Document& doc = ed.doc;
    if (!doc.viewport().showBadf) {
        return;
    }
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    const bool fs = doc.viewport().badfFullscreen;
    ImGuiWindowFlags flags = ImGuiWindowFlags_NoCollapse;
    if (fs) {
        ImGui::SetNextWindowPos(vp->WorkPos);
        ImGui::SetNextWindowSize(vp->WorkSize);
        flags |= ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize;
    } else {
        ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + vp->WorkSize.x - 12, vp->WorkPos.y + 40), ImGuiCond_Appearing,
                                ImVec2(1.0f, 0.0f));
        flags |= ImGuiWindowFlags_AlwaysAutoResize;
    }
    bool open = true;
    ImGui::Begin("sphere grid (BADF): the style over light and view directions", &open, flags);
    bool full = fs;
    if (ImGui::Checkbox("full window (badf fs)", &full) || !open) {
        doc.changeViewport([&](editor::ViewportSettings& v) {
            v.badfFullscreen = open && full;
            v.showBadf = open;
        });
    }
    ImGui::SameLine();
    ImGui::TextDisabled("(?)");
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "Unit spheres shaded by the style. Rows: every light turned up (top) or down by the\n"
            "row's angle. Columns: the camera turned around the sphere by the column's angle,\n"
            "the lights staying in the scene. The middle cell is the style as it is (the lights\n"
            "seen from the front).");
    }
    editor::BadfSettings settings;
    const float labelW = 44, gap = 24;
    if (fs) {
        const ImVec2 avail = ImGui::GetContentRegionAvail();
        const float byW = (avail.x - 2 * labelW - gap) / (2.0f * static_cast<float>(settings.columns));
        const float byH = (avail.y - 70) / static_cast<float>(settings.rows);
        settings.cell = std::clamp(static_cast<int>(std::min(byW, byH)), 16, 256);
    } else {
        settings.cell = 44;
    }
    const int sel = doc.selected();
    const auto update = [&](BadfCache& cache, int layer) {
        if (cache.revision == doc.revision() && cache.layer == layer && cache.settings == settings) {
            return;
        }
        cache.revision = doc.revision();
        cache.layer = layer;
        cache.settings = settings;
        cache.error.clear();
        try {
            if (layer == -1 || (layer >= 0 && layer < static_cast<int>(doc.layerStyle().layers.size()))) {
                cache.grid = editor::computeBadf(doc.layerStyle(), settings, layer);
                ++t.badfComputations;
                render::displayBytes(cache.grid.color, cache.grid.frame, true, false, t.bytes);
                if (!cache.texture) {
                    cache.texture = std::make_unique<gl::Texture>(ed.gl);
                }
                cache.texture->upload(t.bytes.data(), cache.grid.color.width, cache.grid.color.height);
            } else {
                cache.error = "no layer selected";
            }
        } catch (const Error& e) {
            cache.error = e.what();
        }
    };
    update(t.whole, -1);
    update(t.layer, sel);
    const auto drawGrid = [&](const BadfCache& cache, const std::string& title) {
        ImGui::BeginGroup();
        ImGui::TextUnformatted(title.c_str());
        if (!cache.error.empty() || !cache.texture) {
            ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.3f, 1.0f), "%s", cache.error.c_str());
            ImGui::EndGroup();
            return;
        }
        const editor::BadfGrid& g = cache.grid;
        const auto cell = static_cast<float>(g.settings.cell);
        ImGui::Dummy(ImVec2(labelW, ImGui::GetTextLineHeight()));
        ImDrawList* dl = ImGui::GetWindowDrawList();
        const ImVec2 top = ImGui::GetCursorScreenPos();
        for (std::size_t c = 0; c < g.viewDeg.size(); ++c) {
            char buf[16];
            std::snprintf(buf, sizeof buf, "%+.0f°", g.viewDeg[c]);
            const float tw = ImGui::CalcTextSize(buf).x;
            dl->AddText(ImVec2(top.x + labelW + (static_cast<float>(c) + 0.5f) * cell - tw / 2,
                               top.y - ImGui::GetTextLineHeight()),
                        IM_COL32(190, 190, 190, 255), buf);
        }
        for (std::size_t r = 0; r < g.lightDeg.size(); ++r) {
            char buf[16];
            std::snprintf(buf, sizeof buf, "%+.0f°", g.lightDeg[r]);
            dl->AddText(ImVec2(top.x + 2, top.y + (static_cast<float>(r) + 0.5f) * cell - 7),
                        IM_COL32(190, 190, 190, 255), buf);
        }
        ImGui::SetCursorScreenPos(ImVec2(top.x + labelW, top.y));
        ImGui::Image(textureId(cache.texture->name()),
                     ImVec2(static_cast<float>(g.color.width), static_cast<float>(g.color.height)));
        ImGui::TextDisabled("rows: light turned up/down   columns: view turned left/right");
        ImGui::EndGroup();
    };
    drawGrid(t.whole, "the whole style");
    ImGui::SameLine(0, gap);
    const std::string layerName =
        sel >= 0 && sel < static_cast<int>(doc.layerStyle().layers.size())
            ? "the selected layer alone: " + doc.layerStyle().layers[static_cast<std::size_t>(sel)].name
            : std::string("the selected layer alone");
    drawGrid(t.layer, layerName);
    ImGui::End();
}

}  // namespace primshade::editor_ui
