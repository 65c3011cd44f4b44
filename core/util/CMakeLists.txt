# fslab_util: errors, atomic file writes — what every other core library uses.
fslab_add_library(util SOURCES atomic_file.cpp DEPS Eigen3::Eigen)
