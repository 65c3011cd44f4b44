# fslab_io: strict readers and writers of the spec's rig, landmarks, observations and
# floor-parameter files.
fslab_add_library(io SOURCES json_reader.cpp rig.cpp landmarks.cpp floor_params.cpp
  DEPS fslab_camera fslab_util nlohmann_json::nlohmann_json ${OpenCV_LIBS})
