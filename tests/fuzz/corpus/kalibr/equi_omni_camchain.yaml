cam0:
  cam_overlaps: [1, 2]
  camera_model: pinhole
  distortion_coeffs: [-0.01, 0.002, -0.0003, 1.0e-05]
  distortion_model: equidistant
  intrinsics: [280.5, 280.25, 320.5, 240.5]
  resolution: [640, 480]
  rostopic: /cam0/image_raw
cam1:
  T_cn_cnm1:
    - [1.0, 0.0, 0.0, -0.12]
    - [0.0, 1.0, 0.0, 0.0]
    - [0.0, 0.0, 1.0, 0.0]
    - [0.0, 0.0, 0.0, 1.0]
  cam_overlaps: [0]
  camera_model: omni
  distortion_coeffs: [-0.1, 0.02, 0.001, -0.0005]
  distortion_model: radtan
  intrinsics: [1.2, 700.0, 700.0, 320.0, 240.0]
  resolution: [640, 480]
  rostopic: /cam1/image_raw
cam2:
  T_cn_cnm1:
  - [0.0, -1.0, 0.0, 0.0]
  - [1.0, 0.0, 0.0, 0.05]
  - [0.0, 0.0, 1.0, 0.0]
  - [0.0, 0.0, 0.0, 1.0]
  camera_model: pinhole
  distortion_coeffs: [0.0, 0.0, 0.0, 0.0]
  distortion_model: equidistant
  intrinsics: [300, 300, 320, 240]
  resolution: [640, 480]
