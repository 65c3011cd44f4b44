# fslab_io: strict readers and writers of the spec's rig, landmarks and observations files.
fslab_add_library(io SOURCES json_reader.cpp rig.cpp landmarks.cpp
  DEPS fslab_camera nlohmann_json::nlohmann_json ${OpenCV_LIBS})
