exo_add_test(core/rng LIBS exo_core)
exo_add_test(core/node LIBS exo_core)
exo_add_test(core/trajectory LIBS exo_core)
exo_add_test(core/progress LIBS exo_core)
