# fslab_session: the GUI's session files (fslab.session.v1): source, rig, landmarks,
# observations, floor and object parameters in one JSON document.
fslab_add_library(session
  SOURCES session.cpp
  DEPS fslab_objects fslab_io fslab_util nlohmann_json::nlohmann_json)
