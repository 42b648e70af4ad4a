exo_add_test(io/yaml LIBS exo_io)
exo_add_test(io/atomic_file LIBS exo_io)
exo_add_test(io/hdf5 LIBS exo_io)
exo_add_test(io/par LIBS exo_io)
