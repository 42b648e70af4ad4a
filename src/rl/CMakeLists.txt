exo_add_module(rl
  SOURCES mlp.cpp
  DEPS exo_core Eigen3::Eigen Threads::Threads)
