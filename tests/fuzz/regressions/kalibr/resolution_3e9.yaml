cam0:
  cam_overlaps: [1]
  camera_model: ds
  distortion_coeffs: []
  distortion_model: none
  intrinsics: [-0.2, 0.58, 350.1, 350.3, 640.2, 401.7]
  resolution: [3e9, 800]
  rostopic: /cam0/image_raw
cam1:
  T_cn_cnm1:
  - [0.99995000041666526, -0.0099998333341666645, 0.0, -0.1100]
  - [0.0099998333341666645, 0.99995000041666526, 0.0, 0.0005]
  - [0.0, 0.0, 1.0, 0.0020]
  - [0.0, 0.0, 0.0, 1.0]
  cam_overlaps: [0]
  camera_model: eucm
  distortion_coeffs: []
  distortion_model: none
  intrinsics: [0.6, 1.1, 351.0, 350.0, 639.0, 399.0]
  resolution: [1280, 800]
  rostopic: /cam1/image_raw
