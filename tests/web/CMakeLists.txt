# The web viewer in headless Chromium (docs/web.md), label `web`: the page's screenshots of
# assimp-testmodels' glTF2 models under several presets against `primshade render` of the
# same model and camera (integrations/web/test/compare.mjs: mean <= 2/255 and 99% of the
# pixels within 8/255 away from silhouettes), and the page's frame time at 1280x720.
# Without node, npm or chromium these fail rather than skip (scripts/install-deps.sh).
if(PRIMSHADE_SANITIZE)
  return()
endif()
find_program(PRIMSHADE_CHROMIUM chromium)
if(NOT PRIMSHADE_WEB_NODE OR NOT PRIMSHADE_CHROMIUM)
  add_test(NAME web.installed COMMAND sh -c
    "echo 'node, npm or chromium not found: scripts/install-deps.sh installs them' >&2; exit 1")
  set_tests_properties(web.installed PROPERTIES LABELS web)
  return()
endif()

set(_models /usr/share/assimp/models/glTF2)
set(_compare ${PRIMSHADE_WEB_NODE} ${PROJECT_SOURCE_DIR}/integrations/web/test/compare.mjs
  --primshade $<TARGET_FILE:primshade> --dist ${PRIMSHADE_WEB_DIST} --node-modules ${PRIMSHADE_WEB_NODE_MODULES}
  --styles ${PROJECT_SOURCE_DIR}/styles --chromium ${PRIMSHADE_CHROMIUM})
# name, model, then --style / --camera / --size arguments.
function(primshade_web_test name model)
  add_test(NAME web.matches_render.${name}
    COMMAND ${_compare} --out ${CMAKE_CURRENT_BINARY_DIR}/${name} --model ${_models}/${model} ${ARGN})
  set_tests_properties(web.matches_render.${name} PROPERTIES LABELS web TIMEOUT 900
    FAIL_REGULAR_EXPRESSION "FAIL ")
endfunction()
# A CAD engine (fins, creases, coplanar parts): object κ, hard bands, depth and facing drivers, anisotropy.
# Presets without ink lines (cel, comic and ink have them; render draws them, the page does not: docs/web.md).
primshade_web_test(engine 2CylinderEngine-glTF-Binary/2CylinderEngine.glb
  --style default --style two-tone --style xtoon-depth --style brushed-metal --size 400x300)
# Spheres and labels: per-pixel facing, time curves with a world light, the linear blend space.
primshade_web_test(clearcoat ClearCoat-glTF/ClearCoatTest.gltf
  --style facing-rim --style sunset --style wrapped --size 400x300)
# A textured box from two cameras (flat faces: the framing and light spaces).
primshade_web_test(box BoxTextured-glTF-Binary/BoxTextured.glb
  --style plastic --style chalk --camera 30,20,auto --camera -120,35,3.5 --size 320x240)
add_test(NAME web.frame_time
  COMMAND ${_compare} --out ${CMAKE_CURRENT_BINARY_DIR}/frame_time
          --model ${_models}/2CylinderEngine-glTF-Binary/2CylinderEngine.glb --frame-time default)
set_tests_properties(web.frame_time PROPERTIES LABELS web TIMEOUT 900 PASS_REGULAR_EXPRESSION "frame time at 1280x720")
# MatCap: three.js's MeshMatcapMaterial with `primshade bake matcap` of a view-space-light
# style on a sphere against `primshade render` of that sphere (orthographic; compare.mjs --matcap).
add_test(NAME web.matcap_matches_render COMMAND ${_compare} --out ${CMAKE_CURRENT_BINARY_DIR}/matcap
  --matcap plastic --size 320x320)
set_tests_properties(web.matcap_matches_render PROPERTIES LABELS web TIMEOUT 900 FAIL_REGULAR_EXPRESSION "FAIL ")
