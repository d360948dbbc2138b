// The timeline strip and the key buttons (panels.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "panels.hpp"
#include "widgets.hpp"

namespace primshade::editor_ui {

using editor::ParamId;

namespace {

constexpr ImU32 kKeyColor = IM_COL32(240, 200, 60, 255);
constexpr ImU32 kOffColor = IM_COL32(140, 140, 140, 255);

// The key state of a parameter at the current driver value.
struct KeyState {
    Driver driver = Driver::Time;
    std::optional<double> at;  // the driver value keys go at now
    double tolerance = 0;
    int key = -1;  // the key there, or -1
    bool keyed = false;
};

KeyState keyState(const editor::Document& doc, const AnimationUi& ui, int layer, ParamId id, const FrameContext& ctx) {
    KeyState k;
    const Param& p = editor::layerParam(doc.layerStyle().layers[static_cast<std::size_t>(layer)], id);
    const Curve* c = p.curve();
    k.keyed = c != nullptr;
    k.driver = c != nullptr ? c->driver : Driver::Time;
    k.at = editor::driverPosition(doc.layerStyle(), layer, k.driver, driverPositions(doc, ui), ctx);
    k.tolerance =
        editor::keyTolerance(k.driver, doc.timeline(), editor::driverDomain(k.driver, doc.timeline(), ctx, c));
    if (c != nullptr && k.at) {
        k.key = editor::keyAt(*c, *k.at, k.tolerance);
    }
    return k;
}

std::string describe(Driver driver, double x) {
    char buf[64];
    if (driver == Driver::Time) {
        std::snprintf(buf, sizeof buf, "t = %.3g s", x);
    } else {
        std::snprintf(buf, sizeof buf, "%s = %.3f", editor::driverName(driver), x);
    }
    return buf;
}

void diamond(ImDrawList* dl, ImVec2 c, float r, ImU32 color, bool filled) {
    const ImVec2 a(c.x, c.y - r), b(c.x + r, c.y), d(c.x, c.y + r), e(c.x - r, c.y);
    if (filled) {
        dl->AddQuadFilled(a, b, d, e, color);
    } else {
        dl->AddQuad(a, b, d, e, color, 1.5f);
    }
}

}  // namespace

editor::DriverPositions driverPositions(const editor::Document& doc, const AnimationUi& ui) {
    editor::DriverPositions p;
    p.time = doc.timeline().time();
    p.cursor = ui.cursor;
    return p;
}

void drawTimeline(editor::Document& doc, AnimationUi& ui, float width) {
    editor::Timeline t = doc.timeline();  // the strip's edits, set at the end
    ImGui::PushID("timeline");
    if (ImGui::Button(t.playing() ? "pause" : "play", ImVec2(52, 0))) {
        t.toggle();
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("Play or pause the view at the timeline's fps (Space).");
    }
    ImGui::SameLine();
    if (ImGui::Button("|<")) {
        t.setFrame(t.firstFrame());
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("Back to the first frame.");
    }
    ImGui::SameLine();
    const float controls = 330.0f;
    ImGui::SetNextItemWidth(std::max(width - controls - 100.0f, 120.0f));
    int frame = t.frame();
    char format[64];
    std::snprintf(format, sizeof format, "frame %%d   %.2f s", t.time());
    if (ImGui::SliderInt("##frame", &frame, t.firstFrame(), t.lastFrame(), format)) {
        t.setFrame(frame);
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("Scrub: drag to show another frame (frame n is at n / fps seconds).");
    }
    // The selected layer's time keys, as ticks on the slider.
    const ImVec2 r0 = ImGui::GetItemRectMin(), r1 = ImGui::GetItemRectMax();
    const int sel = doc.selected();
    if (sel >= 0 && sel < static_cast<int>(doc.layerStyle().layers.size()) && t.lastFrame() > t.firstFrame()) {
        ImDrawList* dl = ImGui::GetWindowDrawList();
        const float grab = ImGui::GetStyle().GrabMinSize;
        const Layer& L = doc.layerStyle().layers[static_cast<std::size_t>(sel)];
        const auto tick = [&](double seconds) {
            const double f = (seconds * t.fps() - t.firstFrame()) / (t.lastFrame() - t.firstFrame());
            if (f >= -1e-9 && f <= 1 + 1e-9) {
                const float x = r0.x + grab / 2 + static_cast<float>(f) * (r1.x - r0.x - grab);
                diamond(dl, ImVec2(x, r1.y - 3), 3.0f, kKeyColor, true);
            }
        };
        const auto curveTicks = [&](const Param& p) {
            const Curve* c = p.curve();
            if (c != nullptr && c->driver == Driver::Time) {
                for (const CurveKey& k : c->keys) {
                    tick(k.x);
                }
            }
        };
        for (const editor::ParamInfo& info : editor::paramInfos()) {
            curveTicks(editor::layerParam(L, info.id));
        }
        if (const auto* ae = std::get_if<AzimuthElevation>(&L.light.direction)) {  // the light's angles
            curveTicks(ae->azimuth);
            curveTicks(ae->elevation);
        }
        if (const auto* rc = std::get_if<RampCurve>(&L.ramp); rc != nullptr && rc->driver == Driver::Time) {
            for (const RampKey& k : rc->keys) {
                tick(k.x);
            }
        }
    }
    ImGui::SameLine();
    int first = t.firstFrame(), last = t.lastFrame();
    ImGui::SetNextItemWidth(80);
    if (ImGui::DragInt("##first", &first, 0.2f, 0, t.lastFrame(), "from %d")) {
        t.setRange(first, t.lastFrame());
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("The first frame of the range (drag, or double-click to type).");
    }
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80);
    if (ImGui::DragInt("##last", &last, 0.2f, t.firstFrame(), 1000000, "to %d")) {
        t.setRange(t.firstFrame(), last);
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("The last frame of the range (inclusive); playback loops over the range.");
    }
    ImGui::SameLine();
    double fps = t.fps();
    const double lo = 1, hi = 240;
    ImGui::SetNextItemWidth(70);
    if (ImGui::DragScalar("##fps", ImGuiDataType_Double, &fps, 0.1f, &lo, &hi, "%.0f fps")) {
        t.setFps(fps);
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("Frames per second (as primshade render --fps).");
    }
    ImGui::SameLine();
    ImGui::Checkbox("curves", &ui.showCurves);
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("The curve editor of the selected parameter (right-click a key button).");
    }
    ImGui::PopID();
    doc.changeTimeline([&](editor::Timeline& now) { now = t; });
}

void drawKeyButton(editor::Document& doc, AnimationUi& ui, int layer, ParamId id, const FrameContext& ctx) {
    const KeyState k = keyState(doc, ui, layer, id, ctx);
    const float size = ImGui::GetFrameHeight();
    const ImVec2 p = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("key", ImVec2(size * 0.8f, size),
                           ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
    const bool hovered = ImGui::IsItemHovered();
    const ImVec2 c(p.x + size * 0.4f, p.y + size * 0.5f);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImU32 color = k.keyed ? kKeyColor : kOffColor;
    diamond(dl, c, size * 0.3f, color, k.key >= 0);
    if (hovered) {
        diamond(dl, c, size * 0.38f, IM_COL32(255, 255, 255, 160), false);
    }
    const editor::ParamInfo& info = editor::paramInfo(id);
    if (ImGui::IsItemClicked(ImGuiMouseButton_Right)) {
        ui.showCurves = true;
        ui.curveParam = id;
        ui.selectedKey = k.key;
    } else if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) {
        if (k.key >= 0) {
            editor::deleteKey(doc, layer, id, k.key);
        } else if (k.at) {
            editor::addKey(doc, layer, id, *k.at, Driver::Time, k.tolerance);
            ui.curveParam = id;
        }
    }
    if (hovered) {
        if (!k.at) {
            ImGui::SetTooltip(
                "%s is keyed on %s: hover the model to choose the %s to key at.\nRight click: curve editor.",
                info.label, editor::driverName(k.driver), editor::driverName(k.driver));
        } else if (k.key >= 0) {
            ImGui::SetTooltip("Delete the key of %s at %s.\nRight click: curve editor.", info.label,
                              describe(k.driver, *k.at).c_str());
        } else {
            ImGui::SetTooltip("Key %s at %s (its value there).\nRight click: curve editor.", info.label,
                              describe(k.driver, *k.at).c_str());
        }
    }
}

int drawRampKeyButton(editor::Document& doc, AnimationUi& ui, int layer, const FrameContext& ctx) {
    const auto keyAtNow = [&](Driver& driver, std::optional<double>& at, double& tolerance) {
        const auto* rc = std::get_if<RampCurve>(&doc.layerStyle().layers[static_cast<std::size_t>(layer)].ramp);
        driver = rc != nullptr ? rc->driver : Driver::Time;
        at = editor::driverPosition(doc.layerStyle(), layer, driver, driverPositions(doc, ui), ctx);
        tolerance =
            editor::keyTolerance(driver, doc.timeline(), editor::driverDomain(driver, doc.timeline(), ctx, nullptr));
        return rc != nullptr && at ? editor::rampKeyAt(*rc, *at, tolerance) : -1;
    };
    Driver driver = Driver::Time;
    std::optional<double> at;
    double tolerance = 0;
    const int key = keyAtNow(driver, at, tolerance);
    const bool keyed = std::holds_alternative<RampCurve>(doc.layerStyle().layers[static_cast<std::size_t>(layer)].ramp);
    const float size = ImGui::GetFrameHeight();
    const ImVec2 p = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("rampkey", ImVec2(size * 0.8f, size));
    const ImVec2 c(p.x + size * 0.4f, p.y + size * 0.5f);
    diamond(ImGui::GetWindowDrawList(), c, size * 0.3f, keyed ? kKeyColor : kOffColor, key >= 0);
    if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) {
        if (key >= 0) {
            editor::deleteRampKey(doc, layer, key);
        } else if (at) {
            editor::addRampKey(doc, layer, *at, Driver::Time, tolerance);
        }
    }
    if (ImGui::IsItemHovered()) {
        if (!at) {
            ImGui::SetTooltip("The colour profile is keyed on %s: hover the model to choose where to key.",
                              editor::driverName(driver));
        } else if (key >= 0) {
            ImGui::SetTooltip("Delete the colour profile's key at %s.", describe(driver, *at).c_str());
        } else {
            ImGui::SetTooltip("Key the colour profile at %s (as it is there); the ramp editor then edits that key.",
                              describe(driver, *at).c_str());
        }
    }
    ImGui::SameLine();
    const auto* rc = std::get_if<RampCurve>(&doc.layerStyle().layers[static_cast<std::size_t>(layer)].ramp);
    if (rc == nullptr) {
        ImGui::TextDisabled("K: not keyed");
    } else {
        ImGui::TextDisabled("K keyed on %s:", editor::driverName(driver));
        for (std::size_t i = 0; i < rc->keys.size() && i < 12; ++i) {
            ImGui::SameLine();
            ImGui::PushID(static_cast<int>(i));
            const bool here = static_cast<int>(i) == key;
            if (here) {
                ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.75f, 0.6f, 0.15f, 1.0f));
            }
            const std::string label = std::to_string(i + 1);
            if (ImGui::SmallButton(label.c_str()) && driver == Driver::Time) {
                const double x = rc->keys[i].x;
                doc.changeTimeline([x](editor::Timeline& t) { t.setTime(x); });
            }
            if (here) {
                ImGui::PopStyleColor();
            }
            if (ImGui::IsItemHovered()) {
                ImGui::SetTooltip("Key %zu at %s%s", i + 1, describe(driver, rc->keys[i].x).c_str(),
                                  driver == Driver::Time ? ": click to go there" : "");
            }
            ImGui::PopID();
        }
    }
    return keyAtNow(driver, at, tolerance);
}

void drawKeyedSlider(editor::Document& doc, AnimationUi& ui, int layer, ParamId id, const char* label,
                     const FrameContext& ctx, float width) {
    const KeyState k = keyState(doc, ui, layer, id, ctx);
    const Param& p = editor::layerParam(doc.layerStyle().layers[static_cast<std::size_t>(layer)], id);
    const Curve* c = p.curve();
    const editor::ParamInfo& info = editor::paramInfo(id);
    double v = c == nullptr ? p.evaluate(0) : c->evaluate(k.at.value_or(c->keys.front().x));
    const std::string format = std::string(id == ParamId::Transition ? "%.2f" : "%.3f") + info.unit + " (" +
                               editor::driverName(k.driver) + ")";
    ImGui::SetNextItemWidth(width);
    ImGui::BeginDisabled(!k.at);
    const ImGuiSliderFlags flags = id == ParamId::Transition ? ImGuiSliderFlags_Logarithmic : 0;
    const bool changed = valueSlider(label, &v, info.min, info.max, format.c_str(), flags) && k.at;
    trackInteraction(doc, (std::string("set ") + info.label).c_str(), changed,
                     [&] { editor::setKeyValue(doc, layer, id, *k.at, v, k.tolerance, k.driver); });
    ImGui::EndDisabled();
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
        if (k.at) {
            ImGui::SetTooltip("%s, keyed on %s: the value at %s; dragging keys it there.\n%s\n%s", info.label,
                              editor::driverName(k.driver), describe(k.driver, *k.at).c_str(), info.help, kSliderHint);
        } else {
            ImGui::SetTooltip("%s, keyed on %s: hover the model to choose the %s to edit.\n%s", info.label,
                              editor::driverName(k.driver), editor::driverName(k.driver), info.help);
        }
    }
}

}  // namespace primshade::editor_ui
