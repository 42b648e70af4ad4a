# gait: the closed loop (sim sensors → GH2010 reflex controller → excitations), episode rollouts and SCONE's gait
# measures as pure functions of a rollout. No files, no printing.
if(TARGET exo_sim AND TARGET exo_control)
  exo_add_module(gait
    SOURCES recorder.cpp closed_loop.cpp measures.cpp walker.cpp
    DEPS exo_sim exo_control exo_model exo_core)
endif()
