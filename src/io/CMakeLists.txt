# io: the only module that touches files (YAML, JSON, HDF5, CSV, .par, .sto, checkpoints; atomic publish, hashing).
file(GLOB _io_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
exo_add_module(io
  SOURCES ${_io_sources}
  DEPS exo_core yaml-cpp nlohmann_json::nlohmann_json hdf5::hdf5_cpp hdf5::hdf5 OpenSSL::Crypto)
