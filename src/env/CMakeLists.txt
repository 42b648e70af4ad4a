# env: the exoskeleton gait environment (rl::Env) on the closed reflex loop (gait::Walker). No files, no printing.
if(TARGET exo_gait AND TARGET exo_rl)
  exo_add_module(env
    SOURCES exo_env.cpp
    DEPS exo_gait exo_sim exo_control exo_rl exo_model exo_core)
endif()
