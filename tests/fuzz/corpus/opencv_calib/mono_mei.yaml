%YAML:1.0
---
image_width: 640
image_height: 480
K: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 700., 0., 320., 0., 700., 240., 0., 0., 1. ]
D: [ -0.1, 0.02, 0.001, -0.0005 ]
xi: 1.2
