if(TARGET exo_tune AND TARGET exo_io)
  exo_add_test(tune/tune LIBS exo_tune exo_io)
endif()
