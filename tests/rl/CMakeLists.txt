exo_add_test(rl/mlp LIBS exo_rl)
exo_add_test(rl/normalizer LIBS exo_rl)
exo_add_test(rl/policy LIBS exo_rl)
exo_add_test(rl/ppo LIBS exo_rl)
