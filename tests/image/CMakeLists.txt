primshade_test(image_tests unit SOURCES pfm_test.cpp exr_test.cpp png_test.cpp gbuffer_io_test.cpp LIBS primshade::image)
