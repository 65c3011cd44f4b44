# fslab_synth: synthetic scenes with ground truth and their fisheye renderer.
fslab_add_library(synth
  SOURCES scene.cpp builtin_scenes.cpp scene_json.cpp texture.cpp raycast.cpp renderer.cpp
          truth.cpp write_scene.cpp walk.cpp
  DEPS fslab_io ${OpenCV_LIBS} Threads::Threads)
