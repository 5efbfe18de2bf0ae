heritage_add_test_suite(heritage_render_tests
  SOURCES
    brdf_reference_test.cpp
    ggx_integrals_test.cpp
    shader_variant_test.cpp
    gpu_vs_cpu_test.cpp
    stereo_test.cpp
    render_scene_test.cpp
    anisotropy_test.cpp
    cli_render_test.cpp
    timing_test.cpp
  LIBS heritage_render)
