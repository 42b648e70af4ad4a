exo_add_module(core
  SOURCES error.cpp rng.cpp node.cpp
  DEPS Eigen3::Eigen Threads::Threads)
