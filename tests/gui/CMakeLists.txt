# The editor's GUI smoke test: a virtual X server (xvfb-run), xdotool clicks and keys.
# Label "gui". Not in the sanitizer presets' default label set with leaks on: Mesa and
# GLFW leak at unload like the gl tests (CMakePresets.json: asan excludes gui, asan-gl
# runs it with detect_leaks=0).
find_program(PRIMSHADE_XVFB_RUN xvfb-run)
find_program(PRIMSHADE_XDOTOOL xdotool)
# Xvfb runs with -noreset: when the editor (its last client) quits, a server reset would
# refuse the script's next xdotool call ("Can't open display").
if(PRIMSHADE_XVFB_RUN AND PRIMSHADE_XDOTOOL AND TARGET primshade_editor_app)
  set(mesh /usr/share/assimp/models/PLY/Wuson.ply)
  if(NOT EXISTS ${mesh})
    set(mesh builtin:sphere)
  endif()
  add_test(NAME gui_editor_smoke
    COMMAND ${PRIMSHADE_XVFB_RUN} -a -s "-screen 0 1600x1000x24 -noreset"
            ${CMAKE_CURRENT_SOURCE_DIR}/editor_smoke.sh $<TARGET_FILE:primshade_editor_app> ${mesh}
            ${CMAKE_CURRENT_BINARY_DIR}/smoke)
  # RUN_SERIAL: xdotool's input reaches an editor drawing a frame every few hundred ms when
  # the other tests of `ctest -j` load the two cores; alone it is robust and quick.
  set_tests_properties(gui_editor_smoke PROPERTIES LABELS gui TIMEOUT 300 RUN_SERIAL TRUE)
  # The value sliders: a plain click does not jump a slider, Ctrl+click types a value.
  add_test(NAME gui_editor_sliders
    COMMAND ${PRIMSHADE_XVFB_RUN} -a -s "-screen 0 1600x1000x24 -noreset"
            ${CMAKE_CURRENT_SOURCE_DIR}/editor_sliders.sh $<TARGET_FILE:primshade_editor_app>
            ${CMAKE_CURRENT_BINARY_DIR}/sliders)
  set_tests_properties(gui_editor_sliders PROPERTIES LABELS gui TIMEOUT 300 RUN_SERIAL TRUE)
  # A drag is one undo step; Escape during a drag cancels it and records nothing.
  add_test(NAME gui_editor_drag
    COMMAND ${PRIMSHADE_XVFB_RUN} -a -s "-screen 0 1600x1000x24 -noreset"
            ${CMAKE_CURRENT_SOURCE_DIR}/editor_drag.sh $<TARGET_FILE:primshade_editor_app>
            ${CMAKE_CURRENT_BINARY_DIR}/drag)
  set_tests_properties(gui_editor_drag PROPERTIES LABELS gui TIMEOUT 300 RUN_SERIAL TRUE)
  # File > Import MatCap: the fit in the background with a progress bar, the result opened
  # and saved, a cancelled import changing nothing (ImageMagick's import and compare).
  find_program(PRIMSHADE_IM_CONVERT convert)
  find_program(PRIMSHADE_IM_COMPARE2 compare)
  find_program(PRIMSHADE_IM_IMPORT2 import)
  if(PRIMSHADE_IM_CONVERT AND PRIMSHADE_IM_COMPARE2 AND PRIMSHADE_IM_IMPORT2)
    add_test(NAME gui_editor_matcap
      COMMAND ${PRIMSHADE_XVFB_RUN} -a -s "-screen 0 1600x1000x24 -noreset"
              ${CMAKE_CURRENT_SOURCE_DIR}/editor_matcap.sh $<TARGET_FILE:primshade_editor_app>
              $<TARGET_FILE:primshade> ${CMAKE_CURRENT_BINARY_DIR}/matcap)
    set_tests_properties(gui_editor_matcap PROPERTIES LABELS gui TIMEOUT 300 RUN_SERIAL TRUE)
  endif()
  # The timeline: playing an animated style, Space to play and pause, no CPU while paused.
  find_program(PRIMSHADE_IM_COMPARE compare)
  find_program(PRIMSHADE_IM_IMPORT import)
  if(PRIMSHADE_IM_COMPARE AND PRIMSHADE_IM_IMPORT)
    add_test(NAME gui_editor_play
      COMMAND ${PRIMSHADE_XVFB_RUN} -a -s "-screen 0 1600x1000x24 -noreset"
              ${CMAKE_CURRENT_SOURCE_DIR}/editor_play.sh $<TARGET_FILE:primshade_editor_app>
              ${PROJECT_SOURCE_DIR}/styles/sunset.json ${CMAKE_CURRENT_BINARY_DIR}/play)
    set_tests_properties(gui_editor_play PROPERTIES LABELS gui TIMEOUT 300 RUN_SERIAL TRUE)
    # The panels kept as pixels while only the view changes: the window as redrawn.
    add_test(NAME gui_editor_panels
      COMMAND ${PRIMSHADE_XVFB_RUN} -a -s "-screen 0 1600x1000x24 -noreset"
              ${CMAKE_CURRENT_SOURCE_DIR}/editor_panels.sh $<TARGET_FILE:primshade_editor_app>
              ${PROJECT_SOURCE_DIR}/styles/sunset.json ${CMAKE_CURRENT_BINARY_DIR}/panels)
    set_tests_properties(gui_editor_panels PROPERTIES LABELS gui TIMEOUT 300 RUN_SERIAL TRUE)
    # Only the view put on screen while the panels stay: the screen as presented whole.
    add_test(NAME gui_editor_present
      COMMAND ${PRIMSHADE_XVFB_RUN} -a -s "-screen 0 1600x1000x24 -noreset"
              ${CMAKE_CURRENT_SOURCE_DIR}/editor_present.sh $<TARGET_FILE:primshade_editor_app>
              ${CMAKE_CURRENT_BINARY_DIR}/present)
    set_tests_properties(gui_editor_present PROPERTIES LABELS gui TIMEOUT 300 RUN_SERIAL TRUE)
  endif()
  # The lines tab: add a line set (dirty, lines in the view), widen it, save (ImageMagick's
  # import and convert count the view's dark pixels).
  if(PRIMSHADE_IM_CONVERT AND PRIMSHADE_IM_IMPORT2)
    add_test(NAME gui_editor_lines
      COMMAND ${PRIMSHADE_XVFB_RUN} -a -s "-screen 0 1600x1000x24 -noreset"
              ${CMAKE_CURRENT_SOURCE_DIR}/editor_lines.sh $<TARGET_FILE:primshade_editor_app>
              ${CMAKE_CURRENT_BINARY_DIR}/lines)
    set_tests_properties(gui_editor_lines PROPERTIES LABELS gui TIMEOUT 300 RUN_SERIAL TRUE)
  endif()
else()
  message(STATUS "xvfb-run, xdotool or the editor missing: the GUI smoke test is not added")
endif()
