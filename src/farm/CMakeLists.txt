# farm: the only MPI user — the world (initialised only under an MPI launcher) and the job farm that spreads
# independent jobs over its ranks. Debian's Open MPI (openmpi-bin, libopenmpi-dev; scripts/install-deps).
exo_add_module(farm SOURCES farm.cpp DEPS MPI::MPI_C exo_core)
