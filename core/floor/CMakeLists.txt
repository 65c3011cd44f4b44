# fslab_floor: the floor-plane rectification paper's floor heights — floor-plane rectification, bidirectional
# matching, ray-intersection heights, height grids, profiles along a section and their
# output files.
fslab_add_library(floor SOURCES rectification.cpp matcher.cpp heights.cpp floor_pipeline.cpp
  floor_output.cpp floor_warnings.cpp profile.cpp floor_points.cpp height_raster.cpp height_map.cpp
  DEPS fslab_io ${OpenCV_LIBS})
