image_width: 1280
image_height: 800
camera_name: "front cam"
camera_matrix:
  rows: 3
  cols: 3
  data: [561.2, 0, 621.3, 0, 562.8, 380.6, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.31, 0.09, 0.0012, -0.0007, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [561.2, 0, 621.3, 0, 0, 562.8, 380.6, 0, 0, 0, 1, 0]
