# bench_sim_speed: real-time factor and accuracy of the Simbody model per integrator (bench/sim_speed.cpp).
if(TARGET exo_sim AND TARGET exo_io)
  add_executable(bench_sim_speed ${CMAKE_CURRENT_LIST_DIR}/sim_speed.cpp)
  target_compile_options(bench_sim_speed PRIVATE ${EXO_WARNINGS})
  target_compile_definitions(bench_sim_speed PRIVATE EXO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_sim_speed PRIVATE exo_sim exo_io)
endif()
