# tune: the only Ceres user — reflex-gain tuning of the GH2010 controller on closed-loop rollouts (CMA-ES seed from
# src/sim/cmaes.h, then a bounded Ceres trust-region solve on the measure residuals).
if(TARGET exo_gait AND Ceres_FOUND)
  exo_add_module(tune
    SOURCES tune.cpp
    DEPS exo_gait exo_sim exo_control Ceres::ceres Threads::Threads)
endif()
