%YAML:1.0
---
image_0: !!opencv-matrix
   rows: 3
   cols: 1
   dt: "2d"
   data: [ 1.5, 2.5, 3.5, 4.5, 5.5, 6.5 ]
image_1: !!opencv-matrix
   rows: 1
   cols: 2
   dt: "3f"
   data: [ 0., 0., 0., 0.0244, 0., 0. ]
