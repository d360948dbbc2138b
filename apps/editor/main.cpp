// primshade-editor: the GLFW window that hosts primshade::editor_ui (the panels) on a
// gl::Context made from the window's OpenGL context. Everything else lives in the
// libraries: the document and its commands (primshade::editor), the panels
// (primshade::editor_ui), the view's pixels (primshade::render).
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <sys/resource.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/core/memory.hpp"
#include "primshade/core/stopwatch.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/editor/document.hpp"
#include "primshade/editor_ui/editor_ui.hpp"
#include "primshade/editor_ui/window_painter.hpp"
#include "primshade/gl/context.hpp"
#include "primshade/gl/window.hpp"
#include "primshade/image/image.hpp"

namespace {

using namespace primshade;

// A gl::Context on a GLFW window's OpenGL context.
class GlfwContext final : public gl::Context {
public:
    explicit GlfwContext(GLFWwindow* window) : window_(window) {
        glfwMakeContextCurrent(window_);
        info_ = gl::describeCurrentContext("GLFW window");
    }
    const gl::ContextInfo& info() const override { return info_; }
    void makeCurrent() override {
        if (glfwGetCurrentContext() != window_) {
            glfwMakeContextCurrent(window_);
        }
    }

private:
    GLFWwindow* window_;
    gl::ContextInfo info_;
};

editor_ui::Editor* g_editor = nullptr;

void onDrop(GLFWwindow* /*window*/, int count, const char** paths) {
    if (g_editor == nullptr) {
        return;
    }
    std::vector<std::string> files(paths, paths + count);
    g_editor->dropFiles(files);
}

editor_ui::WindowPainter* g_painter = nullptr;

// Part of the window was exposed: what it showed is gone, the next frame is presented whole.
void onRefresh(GLFWwindow* /*window*/) {
    if (g_painter != nullptr) {
        g_painter->invalidatePresented();
    }
}

void onClose(GLFWwindow* window) {
    if (g_editor != nullptr) {
        glfwSetWindowShouldClose(window, GLFW_FALSE);
        g_editor->requestQuit();
    }
}

// Dear ImGui 1.86 reads key state once per frame: a key pressed and released between two
// frames (a quick tap on a slow frame, or xdotool) would never be seen. A release that
// comes in the same batch of events as its press is held back until a frame has run.
struct KeyEvent {
    int key, scancode, mods;
};
std::vector<KeyEvent> g_heldReleases;
std::vector<int> g_pressedThisFrame;

// The editor's shortcut keys as GLFW key codes (editor_ui::EditorOptions::keyCode).
int glfwKeyOf(editor::Key key) {
    if (key >= editor::Key::A && key <= editor::Key::Z) {
        return GLFW_KEY_A + (static_cast<int>(key) - static_cast<int>(editor::Key::A));
    }
    switch (key) {
        case editor::Key::F1: return GLFW_KEY_F1;
        case editor::Key::Delete: return GLFW_KEY_DELETE;
        case editor::Key::Space: return GLFW_KEY_SPACE;
        default: return -1;
    }
}

void onKey(GLFWwindow* window, int key, int scancode, int action, int mods) {
    if (action == GLFW_RELEASE &&
        std::find(g_pressedThisFrame.begin(), g_pressedThisFrame.end(), key) != g_pressedThisFrame.end()) {
        g_heldReleases.push_back({key, scancode, mods});
        return;
    }
    if (action == GLFW_PRESS) {
        g_pressedThisFrame.push_back(key);
    }
    ImGui_ImplGlfw_KeyCallback(window, key, scancode, action, mods);
}

// After a frame: the held releases reach ImGui.
void releaseHeldKeys(GLFWwindow* window) {
    g_pressedThisFrame.clear();
    for (const KeyEvent& e : g_heldReleases) {
        ImGui_ImplGlfw_KeyCallback(window, e.key, e.scancode, GLFW_RELEASE, e.mods);
    }
    g_heldReleases.clear();
}

// User and system CPU time of the whole process (every thread), ms.
double processCpuMs() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    const auto ms = [](const timeval& t) {
        return 1e3 * static_cast<double>(t.tv_sec) + 1e-3 * static_cast<double>(t.tv_usec);
    };
    return ms(u.ru_utime) + ms(u.ru_stime);
}

void onGlfwError(int code, const char* text) {
    std::fprintf(stderr, "primshade-editor: GLFW error %d: %s\n", code, text);
}

struct Args {
    std::vector<std::string> meshes;
    std::string style;
    std::string screenshot;
    int frames = 3;
    int benchmarkFrames = 0;
    std::string benchmark = "edit";
    std::string size;  // empty: 1600x1000; the benchmarks: the window the view fits 1:1
    std::string recovery;
    std::vector<std::string> show;
    int select = -1;
    std::string material;  // --material: the material list's selection at start (SPEC §4c)
    bool play = false;     // start playing the timeline (screenshots: one timeline frame per drawn frame)
    double time = 0;
    double fps = 24;
    std::string range;  // A:B
};

int run(const Args& args) {
    int winW = 1600, winH = 1000;
    if (!args.size.empty() && (std::sscanf(args.size.c_str(), "%dx%d", &winW, &winH) != 2 || winW < 320 || winH < 240 ||
                               winW > 16384 || winH > 16384)) {
        std::cerr << "primshade-editor: --size " << args.size << ": expected WxH, at least 320x240\n";
        return 2;
    }
    editor::Document doc;
    // The document first: a bad style or mesh on the command line is a message in the window.
    std::string startupError;
    glfwSetErrorCallback(onGlfwError);
    if (glfwInit() != GLFW_TRUE) {
        std::cerr << "primshade-editor: no window system (GLFW could not start; is DISPLAY set?)\n";
        return 1;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    GLFWwindow* window = glfwCreateWindow(winW, winH, "primshade editor", nullptr, nullptr);
    if (window == nullptr) {
        std::cerr << "primshade-editor: could not open an OpenGL 4.5 window\n";
        glfwTerminate();
        return 1;
    }
    int status = 0;
    {
        std::unique_ptr<GlfwContext> context;
        try {
            context = std::make_unique<GlfwContext>(window);
        } catch (const Error& e) {
            std::cerr << "primshade-editor: " << e.what() << "\n";
            glfwDestroyWindow(window);
            glfwTerminate();
            return 1;
        }
        const bool benchmark = args.benchmarkFrames > 0;
        glfwSwapInterval(benchmark || !args.screenshot.empty() ? 0 : 1);

        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGuiIO& io = ImGui::GetIO();
        io.IniFilename = nullptr;  // the layout is fixed; nothing to remember
        ImGui::StyleColorsDark();
        // DejaVu Sans where Debian has it (fonts-dejavu-core): the panels write α τ λ μ χ and °.
        const char* const fontFile = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
        if (std::filesystem::exists(fontFile)) {
            static const ImWchar ranges[] = {0x0020, 0x00FF, 0x0370, 0x03FF, 0x2010, 0x2027,
                                             0x2190, 0x21FF, 0x2200, 0x22FF, 0};
            io.Fonts->AddFontFromFileTTF(fontFile, 15.0f, nullptr, ranges);
        }
        ImGui_ImplGlfw_InitForOpenGL(window, true);
        glfwSetKeyCallback(window, onKey);
        ImGui_ImplOpenGL3_Init("#version 450 core");

        editor_ui::EditorOptions options;
        options.keyCode = glfwKeyOf;
        int firstFrame = doc.timeline().firstFrame(), lastFrame = doc.timeline().lastFrame();
        if (!args.range.empty()) {
            if (std::sscanf(args.range.c_str(), "%d:%d", &firstFrame, &lastFrame) != 2 || firstFrame < 0 ||
                lastFrame < firstFrame) {
                std::cerr << "primshade-editor: --range " << args.range << ": expected A:B with 0 <= A <= B\n";
                status = 2;
            }
        }
        const bool play = args.play || (benchmark && args.benchmark == "play");
        doc.changeTimeline([&](editor::Timeline& t) {
            t.setFps(args.fps);
            t.setRange(firstFrame, lastFrame);
            t.setTime(args.time);
            if (play) {
                t.play();
            }
        });
        if (play) {
            if (!args.screenshot.empty() || benchmark) {
                options.playbackStep = 1.0 / doc.timeline().fps();
            }
        }
        if (benchmark) {
            options.fixedViewSize = std::make_pair(1280, 720);
        } else {
            options.recentFile = editor::configFolder() / "recent-styles.txt";
        }
        doc.setRecoveryPath(args.recovery.empty() ? editor::configFolder() / "recovery.json"
                                                  : std::filesystem::path(args.recovery));
        if (benchmark) {
            doc.setRecoveryPath({});
        }
        if (status == 0) {
            editor_ui::Editor ui(*context, doc, options);
            g_editor = &ui;
            glfwSetDropCallback(window, onDrop);
            glfwSetWindowCloseCallback(window, onClose);
            if (!args.meshes.empty()) {
                ui.openMeshes(args.meshes);
            }
            if (!args.style.empty()) {
                ui.openStyle(args.style);
            }
            if (benchmark) {
                // The benchmark style's first layer: the edited one.
                doc.select(0);
            }
            if (!args.material.empty()) {
                doc.selectMaterial(args.material);
            }
            if (args.select >= 0) {
                doc.select(args.select);
            }
            for (const std::string& panel : args.show) {
                ui.show(panel);
            }

            // The panels are kept as pixels while only the view changes (window_painter.hpp);
            // PRIMSHADE_EDITOR_REDRAW_PANELS=1 draws them every frame.
            editor_ui::WindowPainter painter;
            const char* redraw = std::getenv("PRIMSHADE_EDITOR_REDRAW_PANELS");
            painter.redrawPanels = redraw != nullptr && std::string(redraw) == "1";
            // On a software rasteriser under X11, a frame that changes only the view puts the
            // view window's box on screen alone (WindowPainter::presentRegions);
            // PRIMSHADE_EDITOR_PRESENT_WHOLE=1 swaps whole frames. A screenshot reads the back
            // buffer: whole frames there.
            const char* whole = std::getenv("PRIMSHADE_EDITOR_PRESENT_WHOLE");
            painter.presentRegions = args.screenshot.empty() && (whole == nullptr || std::string(whole) != "1") &&
                                     context->info().software && gl::canPresentRegion();
            g_painter = &painter;
            glfwSetWindowRefreshCallback(window, onRefresh);
            const auto present = [&] {
                if (const auto& boxes = painter.presentBoxes()) {
                    for (const std::array<int, 4>& b : *boxes) {
                        gl::presentRegion(b[0], b[1], b[2], b[3]);
                    }
                } else {
                    glfwSwapBuffers(window);
                }
            };
            const auto frame = [&] {
                ImGui_ImplOpenGL3_NewFrame();
                ImGui_ImplGlfw_NewFrame();
                ImGui::NewFrame();
                ui.draw();
                ImGui::Render();
                int fbW = 0, fbH = 0;
                glfwGetFramebufferSize(window, &fbW, &fbH);
                painter.paint(*ImGui::GetDrawData(), fbW, fbH, {0.1f, 0.1f, 0.11f}, ui.viewPictureBox());
                releaseHeldKeys(window);
            };

            if (benchmark) {
                // Warm-up: the first frames build the G-buffer, compile the programs, lay out.
                // Without --size the window is laid out so that its view panel is the
                // 1280x720 view's size: shown 1:1 (blitted), as a view at its panel's size
                // always is (a smaller --size shows it scaled into its panel).
                for (int i = 0, fitted = 0; i < 3 || (args.size.empty() && fitted < 2 && i < 8); ++i) {
                    frame();
                    present();
                    glfwPollEvents();
                    const auto [pw, ph] = ui.viewPanelSize();
                    const auto [vw, vh] = *options.fixedViewSize;
                    if (!args.size.empty() || (pw == vw && ph == vh)) {
                        ++fitted;  // two frames running at that size
                    } else {
                        int w = 0, h = 0;
                        glfwGetWindowSize(window, &w, &h);
                        glfwSetWindowSize(window, w + vw - pw, h + vh - ph);
                        fitted = 0;
                    }
                }
                const bool orbit = args.benchmark == "orbit";
                double sum = 0;
                render::ViewFrameInfo parts;  // summed over the frames
                int viewFrames = 0;
                const std::size_t reused0 = painter.framesReused();
                const std::size_t partial0 = painter.framesPresentedInPart();
                const double cpu0 = processCpuMs();
                const bool edit = !orbit && args.benchmark != "play";
                if (edit) {
                    doc.beginInteraction("benchmark");  // one slider drag: previews, one undo step
                }
                for (int i = 0; i < args.benchmarkFrames; ++i) {
                    const auto t0 = SteadyClock::now();
                    if (orbit) {
                        ui.orbitBy(2.0);
                    } else if (args.benchmark == "play") {
                        // The timeline moves one frame per drawn frame (EditorOptions::playbackStep).
                    } else {
                        // The selected layer's cut-off (the first layer unless --select).
                        const Layer& L = doc.style().layers.at(static_cast<std::size_t>(std::max(doc.selected(), 0)));
                        const double c = L.cutoff.isConstant() ? L.cutoff.constant() : 90.0;
                        doc.setParam(editor::ParamId::Cutoff, (i % 2) != 0 ? c + 1.0 : c - 1.0, false,
                                     editor::ModifyMode::Set);
                    }
                    const int drawnBefore = ui.viewFramesRendered();
                    frame();
                    present();
                    glfwPollEvents();
                    sum += msSince(t0);
                    if (ui.viewFramesRendered() != drawnBefore) {
                        const render::ViewFrameInfo& f = ui.lastViewFrame();
                        parts.gbufferMs += f.gbufferMs;
                        parts.readbackMs += f.readbackMs;
                        parts.shadeMs += f.shadeMs;
                        parts.displayMs += f.displayMs;
                        parts.layersComputed += f.layersComputed;
                        ++viewFrames;
                    }
                }
                const double cpuPerFrame = (processCpuMs() - cpu0) / args.benchmarkFrames;
                doc.commit();
                const render::ViewFrameInfo& last = ui.lastViewFrame();
                std::printf("last view frame: G-buffer %.1f ms, read-back %.1f ms, shading %.1f ms, display %.1f ms\n",
                            last.gbufferMs, last.readbackMs, last.shadeMs, last.displayMs);
                std::printf("view %dx%d, %s, %s, last frame path: %s\n", ui.viewport().width(), ui.viewport().height(),
                            args.benchmark.c_str(), ui.viewport().rendererName().c_str(),
                            ui.lastViewFrame().path.c_str());
                int fbW = 0, fbH = 0;
                glfwGetFramebufferSize(window, &fbW, &fbH);
                const auto [pw, ph] = ui.viewPanelSize();
                std::printf("window %dx%d, the view %s\n", fbW, fbH,
                            pw >= ui.viewport().width() && ph >= ui.viewport().height() ? "shown 1:1"
                                                                                        : "scaled into its panel");
                if (!ui.message().empty()) {
                    std::printf("message: %s\n", ui.message().c_str());
                }
                // The means over the frames that drew the view, and the rest of the window frame
                // (the panels, ImGui's draw, the swap) over every frame.
                const double n = std::max(viewFrames, 1);
                const double view = (parts.gbufferMs + parts.readbackMs + parts.shadeMs + parts.displayMs) / n;
                std::printf(
                    "mean view frame (%d of %d frames): G-buffer %.1f ms, read-back %.1f ms, shading %.1f ms "
                    "(%.1f layers' first pass), display %.1f ms; the rest of the window frame %.1f ms\n",
                    viewFrames, args.benchmarkFrames, parts.gbufferMs / n, parts.readbackMs / n, parts.shadeMs / n,
                    parts.layersComputed / n, parts.displayMs / n,
                    sum / args.benchmarkFrames - view * viewFrames / args.benchmarkFrames);
                std::printf("process CPU time per frame: %.1f ms (every thread; the X server's not counted)\n",
                            cpuPerFrame);
                std::printf("panels kept as pixels in %zu of %d frames, the view window presented alone in %zu\n",
                            painter.framesReused() - reused0, args.benchmarkFrames,
                            painter.framesPresentedInPart() - partial0);
                std::printf("mean frame time: %.2f ms\n", sum / args.benchmarkFrames);
            } else if (!args.screenshot.empty()) {
                for (int i = 0; i < std::max(args.frames, 1); ++i) {
                    frame();
                    if (i + 1 < args.frames) {
                        glfwSwapBuffers(window);
                        glfwPollEvents();
                    }
                }
                int fbW = 0, fbH = 0;
                glfwGetFramebufferSize(window, &fbW, &fbH);
                const std::vector<unsigned char> px = gl::readWindowPixels(fbW, fbH);
                image::ImageF img(fbW, fbH, 3);
                for (std::size_t i = 0, n = static_cast<std::size_t>(fbW) * static_cast<std::size_t>(fbH); i < n; ++i) {
                    for (std::size_t c = 0; c < 3; ++c) {
                        img.data[3 * i + c] = static_cast<float>(px[4 * i + c]) / 255.0f;
                    }
                }
                try {
                    OutputSet out;
                    image::writePng(out.add(args.screenshot), img);
                    out.commit();
                    std::printf("wrote %s: %dx%d after %d frames, the panels kept as pixels in %zu\n",
                                args.screenshot.c_str(), fbW, fbH, std::max(args.frames, 1), painter.framesReused());
                } catch (const Error& e) {
                    std::cerr << "primshade-editor: " << e.what() << "\n";
                    status = 1;
                }
                if (!ui.message().empty()) {
                    std::cerr << "primshade-editor: " << ui.message() << "\n";
                }
            } else {
                // The title changes once the first frames are on screen (the GUI test waits for it).
                std::string title = "primshade editor";
                auto lastTick = SteadyClock::now();
                while (!ui.shouldQuit()) {
                    frame();
                    present();
                    if (ui.windowTitle() != title) {
                        title = ui.windowTitle();
                        glfwSetWindowTitle(window, title.c_str());
                    }
                    if (ui.wantsFrames()) {
                        glfwPollEvents();
                    } else if (ui.playing()) {
                        // Playing: woken for the timeline's next frame (or an input before it).
                        glfwWaitEventsTimeout(std::max(ui.secondsToNextFrame(), 0.001));
                        const auto now = SteadyClock::now();
                        if (now - lastTick > std::chrono::seconds(1)) {
                            ui.tick();
                            lastTick = now;
                        }
                    } else if (ui.busy()) {
                        // A background fit: its progress bar is drawn again ten times a second.
                        glfwWaitEventsTimeout(editor_ui::Editor::kBusyFrameSeconds);
                    } else {
                        // Idle: sleep until an input, waking once a second for autosave and
                        // the style file changing on disk.
                        glfwWaitEventsTimeout(1.0);
                        ui.tick();
                    }
                }
                doc.removeRecovery();
            }
            g_editor = nullptr;
        }
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
    }
    glfwDestroyWindow(window);
    glfwTerminate();
    return status;
}

}  // namespace

int main(int argc, char** argv) {
    primshade::retainFreedMemory();  // frame buffers are reused, not faulted in per frame
    CLI::App app{"primshade-editor: design a shading style on your own model, interactively", "primshade-editor"};
    Args args;
    app.add_option("MESH", args.meshes, "mesh files (default: the built-in scene)");
    app.add_option("-s,--style", args.style, "style file to open");
    app.add_option("--screenshot", args.screenshot, "run --frames frames, write the window as PNG, exit");
    app.add_option("--frames", args.frames, "frames before --screenshot (default 3)")->check(CLI::Range(1, 100000));
    app.add_option("--benchmark-frames", args.benchmarkFrames,
                   "render N frames with the view at 1280x720, print the mean")
        ->check(CLI::Range(1, 100000));
    app.add_option("--benchmark", args.benchmark,
                   "edit: a parameter changes every frame; orbit: the camera turns; play: the timeline plays")
        ->check(CLI::IsMember({"edit", "orbit", "play"}));
    app.add_option("--size", args.size,
                   "window size WxH (default 1600x1000; --benchmark: the window whose view panel is 1280x720)");
    app.add_option(
           "--show", args.show,
           "panels to show: profile, color, light, style, lines, help, shape, curves, camera; tools: badf, badf-fs, "
           "wireframe, no-gizmos, sci-n, sci-k, sci-u, sci-i, sci-a (screenshots)")
        ->check(
            CLI::IsMember({"profile", "color", "light", "style", "lines", "help", "shape", "curves", "camera", "badf",
                           "badf-fs", "wireframe", "no-gizmos", "sci-n", "sci-k", "sci-u", "sci-i", "sci-a"}));
    app.add_flag("--play", args.play, "start playing the timeline (with --screenshot: one frame per drawn frame)");
    app.add_option("--time", args.time, "the timeline's time at start, seconds (default 0)");
    app.add_option("--fps", args.fps, "the timeline's frames per second (default 24)")->check(CLI::Range(1.0, 240.0));
    app.add_option("--range", args.range, "the timeline's frame range A:B (default 0:96)");
    app.add_option("--select", args.select, "select layer N (0 = bottom) at start");
    app.add_option("--material", args.material,
                   "select the material NAME in the material list at start: the layers shown are its style's");
    app.add_option("--recovery", args.recovery, "the autosaved recovery file (default in ~/.config/primshade)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    try {
        return run(args);
    } catch (const std::exception& e) {
        std::cerr << "primshade-editor: " << e.what() << "\n";
        return 1;
    }
}
