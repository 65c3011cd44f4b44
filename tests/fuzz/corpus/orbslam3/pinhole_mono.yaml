%YAML:1.0

# Written by fslab-cli convert from an fslab rig: the calibration of left.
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

Camera.width: 1280
Camera.height: 800

# Not from the calibration: ORB-SLAM3's example values (Examples/Stereo/TUM-VI.yaml); set them for your cameras.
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
