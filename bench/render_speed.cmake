# bench_render_speed: OSMesa frame times (1600x500, filmstrip frames), PNG encoding, filmstrip and Figure 2 timing.
if(TARGET exo_render)
  add_executable(bench_render_speed ${CMAKE_CURRENT_LIST_DIR}/render_speed.cpp)
  target_compile_options(bench_render_speed PRIVATE ${EXO_WARNINGS})
  target_compile_definitions(bench_render_speed PRIVATE EXO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(bench_render_speed PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(bench_render_speed PRIVATE exo_render)
endif()
