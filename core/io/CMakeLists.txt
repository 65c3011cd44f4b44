# fslab_io: strict readers and writers of the spec's files (rig, landmarks, observations,
# floor parameters, recordings, EuRoC folders) and image reading with actionable messages.
fslab_add_library(io
  SOURCES json_reader.cpp rig.cpp landmarks.cpp floor_params.cpp image_io.cpp recording.cpp
          mixed_frame.cpp report.cpp euroc.cpp poses.cpp
  DEPS fslab_camera fslab_util nlohmann_json::nlohmann_json ${OpenCV_LIBS})
target_compile_definitions(fslab_io PRIVATE FSLAB_VERSION="${PROJECT_VERSION}")
