cam0:
  cam_overlaps: []
  camera_model: ds
  distortion_coeffs: []
  distortion_model: none
  intrinsics: [-0.1955460616266326, 0.5935009318467418, 158.2712751012311, 158.23613275664774, 254.9353064641021, 256.8870234619193]
  resolution: [512, 512]
  rostopic: /cam0/image_raw
