# The tests write OpenEXR files by hand (HALF, tiled, multi-part) and decode PNGs with
# stb_image, so they link OpenEXR and stb directly too.
primshade_test(image_tests unit SOURCES pfm_test.cpp exr_test.cpp png_test.cpp gbuffer_io_test.cpp
  exr_header_test.cpp layered_gbuffer_test.cpp plot_raster_test.cpp row_writer_test.cpp format_test.cpp
  gbuffer_albedo_test.cpp gbuffer_shadows_test.cpp
  LIBS primshade::image OpenEXR::OpenEXR PkgConfig::STB)
# Image limits: headers that claim too many pixels (docs/LIMITS.md); writes EXR headers by hand.
primshade_test(image_limits_tests unit SOURCES limits_test.cpp LIBS primshade::image OpenEXR::OpenEXR)
