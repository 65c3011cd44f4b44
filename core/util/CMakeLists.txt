# fslab_util: errors, limits on input, file checks, atomic writes and output sets, SHA-256, the parallel loop — what every other core library uses.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
fslab_add_library(util SOURCES atomic_file.cpp file_checks.cpp limits.cpp output_set.cpp sha256.cpp DEPS Eigen3::Eigen opencv_core
  PRIVATE_DEPS OpenSSL::Crypto)
