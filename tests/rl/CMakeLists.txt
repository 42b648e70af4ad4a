exo_add_test(rl/mlp LIBS exo_rl)
