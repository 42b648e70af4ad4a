# bench_config_load: parse_yaml time of one map of n keys, n doubling (bench/config_load.cpp): linear-looking
# growth (about 2x per doubling) shows the reader is O(n log n), not O(n²).
if(TARGET exo_io)
  add_executable(bench_config_load ${CMAKE_CURRENT_LIST_DIR}/config_load.cpp)
  target_compile_options(bench_config_load PRIVATE ${EXO_WARNINGS})
  target_link_libraries(bench_config_load PRIVATE exo_io)
endif()
