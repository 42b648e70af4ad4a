# bench_sim_speed: real-time factor and accuracy of the Simbody model per integrator (bench/sim_speed.cpp),
# passive fall, standing and the GH2010 reflex walk (src/control).
if(TARGET exo_sim AND TARGET exo_io AND TARGET exo_gait)
  add_executable(bench_sim_speed ${CMAKE_CURRENT_LIST_DIR}/sim_speed.cpp)
  target_compile_options(bench_sim_speed PRIVATE ${EXO_WARNINGS})
  target_compile_definitions(bench_sim_speed PRIVATE EXO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_sim_speed PRIVATE exo_sim exo_gait exo_control exo_io)
endif()
