# bench_train_throughput: end-to-end env steps/s of exo-train's GAIL+PPO loop on ExoEnv, split into simulation,
# inference and updates (bench/train_throughput.cpp).
if(TARGET exo_study)
  add_executable(bench_train_throughput ${CMAKE_CURRENT_LIST_DIR}/train_throughput.cpp)
  target_compile_options(bench_train_throughput PRIVATE ${EXO_WARNINGS})
  target_compile_definitions(bench_train_throughput PRIVATE EXO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_train_throughput PRIVATE exo_study)
endif()
