# fslab_objects: Yamaguchi's 3D measurement — correction images (perspective and
# latitude-longitude rectification, mixed-frame fields), row template matching,
# triangulation, background subtraction, clustering and the ellipse / cylindroid models.
fslab_add_library(objects
  SOURCES objects_params.cpp correction.cpp row_matcher.cpp point_cloud.cpp
          background.cpp clustering.cpp object_model.cpp objects_pipeline.cpp objects_output.cpp
          objects_warnings.cpp
  DEPS fslab_io ${OpenCV_LIBS})
# The row matcher is compiled for AVX-512 and AVX2 besides the baseline (core/util/simd.h);
# no fused multiply-adds, so that every clone gives bit-identical costs.
set_source_files_properties(row_matcher.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
