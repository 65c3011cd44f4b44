# fslab_floor: the floor-plane rectification paper's floor heights — floor-plane rectification, bidirectional
# matching, ray-intersection heights, height grids, profiles along a section and their
# output files.
fslab_add_library(floor SOURCES rectification.cpp matcher.cpp subpixel.cpp heights.cpp floor_pipeline.cpp
  floor_output.cpp floor_warnings.cpp profile.cpp floor_points.cpp height_raster.cpp height_map.cpp
  DEPS fslab_io ${OpenCV_LIBS})
set_source_files_properties(subpixel.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
