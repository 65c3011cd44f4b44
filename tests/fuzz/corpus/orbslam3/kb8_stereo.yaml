%YAML:1.0

# Written by fslab-cli convert from an fslab rig: the calibration of left (Camera1) and right (Camera2).
File.version: "1.0"

Camera.type: "PinHole"

# left (pinhole K, radial-tangential k1, k2, p1, p2)
Camera1.fx: 600.0
Camera1.fy: 601.0
Camera1.cx: 641.3
Camera1.cy: 398.2
Camera1.k1: -0.31
Camera1.k2: 0.09
Camera1.p1: 0.0012
Camera1.p2: -0.0007

# right (pinhole K, radial-tangential k1, k2, p1, p2)
Camera2.fx: 600.0
Camera2.fy: 601.0
Camera2.cx: 639.1999999999999
Camera2.cy: 399.9
Camera2.k1: -0.31
Camera2.k2: 0.09999999999999999
Camera2.p1: 0.0012
Camera2.p2: -0.0007

# c1_from_c2: the second camera's pose in the first camera's frame
Stereo.T_c1_c2: !!opencv-matrix
  rows: 4
  cols: 4
  dt: f
  data: [0.999230564, -0.00375019875, 0.03904083, 0.100000001, 0.00405492028, 0.999961913, -0.00772893848, 0.00200000009, -0.0390103571, 0.00788129959, 0.999207735, -0.00100000005, 0, 0, 0, 1]

Camera.width: 1280
Camera.height: 800

# Not from the calibration: ORB-SLAM3's example values (Examples/Stereo/TUM-VI.yaml); set them for your cameras.
Camera1.overlappingBegin: 0
Camera1.overlappingEnd: 1279
Camera2.overlappingBegin: 0
Camera2.overlappingEnd: 1279
Stereo.ThDepth: 40.0
Camera.fps: 20
Camera.RGB: 1
ORBextractor.nFeatures: 1000
ORBextractor.scaleFactor: 1.2
ORBextractor.nLevels: 8
ORBextractor.iniThFAST: 20
ORBextractor.minThFAST: 7
Viewer.KeyFrameSize: 0.05
Viewer.KeyFrameLineWidth: 1.0
Viewer.GraphLineWidth: 1.0
Viewer.PointSize: 2.0
Viewer.CameraSize: 0.05
Viewer.CameraLineWidth: 2.0
Viewer.ViewpointX: 0.0
Viewer.ViewpointY: -10.0
Viewer.ViewpointZ: -0.1
Viewer.ViewpointF: 2000.0
