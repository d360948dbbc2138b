// Drawing the window with its panels kept as pixels
// (include/primshade/editor_ui/window_painter.hpp).
#include "primshade/editor_ui/window_painter.hpp"

#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <imgui_internal.h>  // ImGuiWindow: which draw lists are the view's

#include <algorithm>
#include <cmath>
#include <unordered_set>
#include <utility>

namespace primshade::editor_ui {

namespace {

// The pixels a draw list may touch: the box of its vertices inside the union of its
// commands' clip rectangles, in whole pixels [x0, x1) x [y0, y1) (empty when x0 >= x1).
struct PixelBox {
    float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool empty() const { return x0 >= x1 || y0 >= y1; }
    bool overlaps(const PixelBox& o) const {
        return !empty() && !o.empty() && x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1;
    }
};

// In the framebuffer's pixels: ImGui's coordinates less DisplayPos, times FramebufferScale
// (what the backend's projection and scissor do).
PixelBox pixelsOf(const ImDrawList& list, const ImDrawData& data) {
    if (list.VtxBuffer.Size == 0 || list.CmdBuffer.Size == 0) {
        return {};
    }
    ImVec2 lo = list.VtxBuffer[0].pos, hi = lo;
    for (const ImDrawVert& v : list.VtxBuffer) {
        lo = ImVec2(std::min(lo.x, v.pos.x), std::min(lo.y, v.pos.y));
        hi = ImVec2(std::max(hi.x, v.pos.x), std::max(hi.y, v.pos.y));
    }
    ImVec4 clip = list.CmdBuffer[0].ClipRect;
    for (const ImDrawCmd& c : list.CmdBuffer) {
        clip = ImVec4(std::min(clip.x, c.ClipRect.x), std::min(clip.y, c.ClipRect.y), std::max(clip.z, c.ClipRect.z),
                      std::max(clip.w, c.ClipRect.w));
    }
    // Pixel i is drawn only where a triangle covers its centre i + 0.5, inside the scissor
    // box that the backend makes of the clip rectangle (allowing for rounding in both).
    const ImVec2 o = data.DisplayPos, k = data.FramebufferScale;
    lo = ImVec2((lo.x - o.x) * k.x, (lo.y - o.y) * k.y);
    hi = ImVec2((hi.x - o.x) * k.x, (hi.y - o.y) * k.y);
    clip = ImVec4((clip.x - o.x) * k.x, (clip.y - o.y) * k.y, (clip.z - o.x) * k.x, (clip.w - o.y) * k.y);
    constexpr float e = 1e-3f;
    return {std::max(std::ceil(lo.x - 0.5f - e), std::floor(clip.x)),
            std::max(std::ceil(lo.y - 0.5f - e), std::floor(clip.y)),
            std::min(std::floor(hi.x - 0.5f + e) + 1, std::ceil(clip.z)),
            std::min(std::floor(hi.y - 0.5f + e) + 1, std::ceil(clip.w))};
}

// b inside the width x height framebuffer.
PixelBox clampTo(const PixelBox& b, int width, int height) {
    return {std::max(b.x0, 0.0f), std::max(b.y0, 0.0f), std::min(b.x1, static_cast<float>(width)),
            std::min(b.y1, static_cast<float>(height))};
}

// The boxes of `regions` but `picture`, as up to four strips each (inside the framebuffer):
// what a frame presented in part clears, the picture's copy covering the rest (a box
// cleared in part costs a software rasteriser about as much as drawing it).
std::vector<PixelBox> stripsAround(const std::vector<PixelBox>& regions, const PixelBox& picture, int width,
                                   int height) {
    std::vector<PixelBox> strips;
    for (const PixelBox& region : regions) {
        const PixelBox r = clampTo(region, width, height);
        if (r.empty()) {
            continue;
        }
        if (!r.overlaps(picture)) {
            strips.push_back(r);
            continue;
        }
        const PixelBox p{std::max(picture.x0, r.x0), std::max(picture.y0, r.y0), std::min(picture.x1, r.x1),
                         std::min(picture.y1, r.y1)};
        for (const PixelBox& strip : {PixelBox{r.x0, r.y0, r.x1, p.y0}, PixelBox{r.x0, p.y1, r.x1, r.y1},
                                      PixelBox{r.x0, p.y0, p.x0, p.y1}, PixelBox{p.x1, p.y0, r.x1, p.y1}}) {
            if (!strip.empty()) {
                strips.push_back(strip);
            }
        }
    }
    return strips;
}

template <typename T>
void append(std::vector<unsigned char>& out, const T& value) {
    const auto* p = reinterpret_cast<const unsigned char*>(&value);
    out.insert(out.end(), p, p + sizeof(T));
}

void appendBytes(std::vector<unsigned char>& out, const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    out.insert(out.end(), p, p + size);
}

// The panels' draw lists as bytes into `out` (everything that decides their pixels) and
// their boxes; false when they cannot be kept as pixels: a callback, a texture other than
// the font atlas, or a list that overlaps one of the view's.
bool panelBytes(const ImDrawData& data, const std::vector<ImDrawList*>& panels, const std::vector<ImDrawList*>& view,
                int width, int height, const std::array<float, 3>& clear, std::vector<unsigned char>& out,
                std::vector<PixelBox>& boxes) {
    out.clear();
    boxes.clear();
    const ImTextureID font = ImGui::GetIO().Fonts->TexID;
    std::vector<PixelBox> viewBoxes;
    viewBoxes.reserve(view.size());
    for (const ImDrawList* list : view) {
        viewBoxes.push_back(pixelsOf(*list, data));
    }
    append(out, width);
    append(out, height);
    append(out, data.DisplayPos);
    append(out, data.DisplaySize);
    append(out, data.FramebufferScale);
    append(out, clear);
    append(out, panels.size());
    for (const ImDrawList* list : panels) {
        const PixelBox box = pixelsOf(*list, data);
        boxes.push_back(box);
        if (std::any_of(viewBoxes.begin(), viewBoxes.end(), [&](const PixelBox& v) { return v.overlaps(box); })) {
            return false;
        }
        append(out, list->VtxBuffer.Size);
        append(out, list->IdxBuffer.Size);
        append(out, list->CmdBuffer.Size);
        for (const ImDrawCmd& c : list->CmdBuffer) {
            if (c.UserCallback != nullptr || c.TextureId != font) {
                return false;
            }
            append(out, c.ClipRect);
            append(out, c.VtxOffset);
            append(out, c.IdxOffset);
            append(out, c.ElemCount);
        }
        appendBytes(out, list->VtxBuffer.Data, sizeof(ImDrawVert) * static_cast<std::size_t>(list->VtxBuffer.Size));
        appendBytes(out, list->IdxBuffer.Data, sizeof(ImDrawIdx) * static_cast<std::size_t>(list->IdxBuffer.Size));
    }
    return true;
}

// ImGui_ImplOpenGL3_RenderDrawData on some of `data`'s lists (in their order).
void drawLists(const ImDrawData& data, std::vector<ImDrawList*>& lists) {
    ImDrawData part = data;
    part.CmdLists = lists.data();
    part.CmdListsCount = static_cast<int>(lists.size());
    part.TotalVtxCount = 0;
    part.TotalIdxCount = 0;
    for (const ImDrawList* list : lists) {
        part.TotalVtxCount += list->VtxBuffer.Size;
        part.TotalIdxCount += list->IdxBuffer.Size;
    }
    ImGui_ImplOpenGL3_RenderDrawData(&part);
}

}  // namespace

void WindowPainter::paint(ImDrawData& data, int width, int height, std::array<float, 3> clear,
                          std::optional<std::array<float, 4>> opaque) {
    presentBoxes_.reset();
    // The view window and its children (anchor pins, tools and overlays draw into them).
    std::unordered_set<const ImDrawList*> viewLists;
    if (ImGuiWindow* view = ImGui::FindWindowByName("view"); view != nullptr) {
        for (ImGuiWindow* w : ImGui::GetCurrentContext()->Windows) {
            if (w->RootWindow == view && w->DrawList != nullptr) {
                viewLists.insert(w->DrawList);
            }
        }
    }
    std::vector<ImDrawList*> panels, view;
    for (int i = 0; i < data.CmdListsCount; ++i) {
        (viewLists.count(data.CmdLists[i]) != 0 ? view : panels).push_back(data.CmdLists[i]);
    }
    // The pixels the view's lists may touch, this frame's and (kept for the next) the last's.
    std::vector<PixelBox> lists;
    for (const ImDrawList* list : view) {
        if (const PixelBox b = pixelsOf(*list, data); !b.empty()) {
            lists.push_back(b);
        }
    }
    std::vector<std::array<float, 4>> lastLists = std::move(lastViewLists_);
    lastViewLists_.clear();
    for (const PixelBox& b : lists) {
        lastViewLists_.push_back({b.x0, b.y0, b.x1, b.y1});
    }
    std::vector<PixelBox> boxes;
    const bool keepable = !redrawPanels && width > 0 && height > 0 && !view.empty() &&
                          panelBytes(data, panels, view, width, height, clear, bytes_, boxes);
    if (keepable && bytes_ == panels_) {
        if (presentRegions && shown_ && layerHoldsPanels_) {
            // The boxes to draw and present alone: the view's lists' of this frame and of the
            // last (what they drew there is drawn over) and the view's picture (drawn by a
            // callback: no vertices), where no panel reaches into what is cleared.
            std::vector<PixelBox> regions = lists;
            for (const std::array<float, 4>& b : lastLists) {
                const PixelBox last{b[0], b[1], b[2], b[3]};
                if (std::none_of(lists.begin(), lists.end(), [&](const PixelBox& r) {
                        return r.x0 <= last.x0 && r.y0 <= last.y0 && r.x1 >= last.x1 && r.y1 >= last.y1;
                    })) {
                    regions.push_back(last);  // not inside a box of this frame's
                }
            }
            PixelBox picture;
            if (opaque) {
                const ImVec2 o = data.DisplayPos, k = data.FramebufferScale;
                picture = {((*opaque)[0] - o.x) * k.x, ((*opaque)[1] - o.y) * k.y, ((*opaque)[2] - o.x) * k.x,
                           ((*opaque)[3] - o.y) * k.y};
            }
            const std::vector<PixelBox> strips = stripsAround(regions, picture, width, height);
            if (std::none_of(boxes.begin(), boxes.end(), [&](const PixelBox& b) {
                    return std::any_of(strips.begin(), strips.end(),
                                       [&](const PixelBox& strip) { return b.overlaps(strip); });
                })) {
                // The panels on screen already: these boxes as a whole frame draws them.
                ++reused_, ++partial_;
                const auto glBox = [&](const PixelBox& b) {
                    return std::array<int, 4>{static_cast<int>(b.x0), height - static_cast<int>(b.y1),
                                              static_cast<int>(b.x1 - b.x0), static_cast<int>(b.y1 - b.y0)};
                };
                std::vector<std::array<int, 4>> present;
                for (const PixelBox& strip : strips) {
                    const std::array<int, 4> b = glBox(strip);
                    gl::clearWindowBox(width, height, b[0], b[1], b[2], b[3], clear[0], clear[1], clear[2]);
                    present.push_back(b);
                }
                if (!picture.empty()) {
                    present.push_back(glBox(clampTo(picture, width, height)));
                }
                gl::bindWindowFramebuffer(width, height);
                drawLists(data, view);
                presentBoxes_ = std::move(present);
                return;
            }
        }
        shown_ = presentRegions;  // presented whole below: the window shows panels_
        if (!layerHoldsPanels_) {
            // The same panels two frames running: drawn once more, into the layer.
            layer_.beginDrawing(width, height, clear[0], clear[1], clear[2]);
            drawLists(data, panels);
            layerHoldsPanels_ = true;
        } else {
            ++reused_;
        }
        // The window cleared, the panels' pixels copied into it: what drawing them gives.
        gl::beginWindowFrame(width, height, clear[0], clear[1], clear[2]);
        for (const PixelBox& b : boxes) {
            const int x0 = static_cast<int>(b.x0), x1 = static_cast<int>(b.x1);
            const int y0 = static_cast<int>(b.y0), y1 = static_cast<int>(b.y1);
            layer_.copyToWindow(x0, y0, x1 - x0, y1 - y0);
        }
        drawLists(data, view);
        return;
    }
    if (keepable) {
        std::swap(panels_, bytes_);
    } else {
        panels_.clear();
    }
    layerHoldsPanels_ = false;
    shown_ = presentRegions && keepable;  // the window shows panels_ once presented whole
    gl::beginWindowFrame(width, height, clear[0], clear[1], clear[2]);
    ImGui_ImplOpenGL3_RenderDrawData(&data);
}

}  // namespace primshade::editor_ui
