if(TARGET exo_gait AND TARGET exo_io)
  exo_add_test(gait/closed_loop LIBS exo_gait exo_io)
  exo_add_test(gait/measures LIBS exo_gait)
endif()
