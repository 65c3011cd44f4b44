cam0:
  cam_overlaps: [1, 2]
  camera_model: pinhole
  
  T_cn_cnm1:
    - [1.0, 0.0, 0.0, -0.12]
    - [0.0, 1.0, 0.0, 0.0]
    - [0.0, 0.0, 1.0, 0.0]
    - [0.0, 0.0, 0.0, 1.0]
  cam_overlaps: [0]
  camera_model: omni
  distortion_coeffs: [-0.1, 0.02, 0.001, -0.0005]
  distortion_model: radtan
  indrinsics: [1.2, 700.0, 700.0, 320.0, 240.0]
  : pinhole
  distortion_coef300, 300, 320, 240]
  resolution: [640, 480]
