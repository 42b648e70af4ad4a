if(TARGET exo_sim AND TARGET exo_io)
  exo_add_test(sim/sim LIBS exo_sim exo_io)
endif()
