exo_add_module(rl
  SOURCES mlp.cpp normalizer.cpp policy.cpp snapshot.cpp worker_pool.cpp ppo.cpp env.cpp toy_envs.cpp discriminator.cpp
          trainer.cpp config.cpp
  DEPS exo_core Eigen3::Eigen Threads::Threads)
