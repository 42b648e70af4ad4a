# bench_config_load: parse_yaml time of one map of n keys, and load_pipeline_config time of a graph of n stages,
# n doubling (bench/config_load.cpp): about 2x per doubling shows both are O(n log n), not O(n²).
if(TARGET exo_io AND TARGET exo_pipeline)
  add_executable(bench_config_load ${CMAKE_CURRENT_LIST_DIR}/config_load.cpp)
  target_compile_options(bench_config_load PRIVATE ${EXO_WARNINGS})
  target_link_libraries(bench_config_load PRIVATE exo_pipeline exo_io)
endif()
