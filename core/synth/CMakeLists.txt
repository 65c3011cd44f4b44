# fslab_synth: synthetic scenes with ground truth and their fisheye renderer.
fslab_add_library(synth SOURCES scene.cpp renderer.cpp
  DEPS fslab_io ${OpenCV_LIBS} Threads::Threads)
