if(TARGET exo_env AND TARGET exo_io)
  exo_add_test(env/exo_env LIBS exo_env exo_io)
endif()
