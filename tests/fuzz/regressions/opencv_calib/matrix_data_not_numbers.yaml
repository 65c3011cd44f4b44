%YAML:1.0
---
image_size: [ 752, 480 ]
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: f
   data: [ 2.8e+02, 0., 3.7e+02, 0., 2.8e+02, 2.4e+02, 0.,%YAML:1.0 0., 1. ]
distortion_coefficients: [ 0.01, -0.002, 0.0003, -0.00001 ]
