%YAML:1.0
---
image_width: 1280
image_height: 800
model: kannala_brandt
K1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 5.5847808786532300e+02, 0., 6.2045851536084300e+02, 0.,
       5.6050676735156800e+02, 3.8193942484834800e+02, 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 4
   dt: d
   data: [ -1.4613319981768e-03, -3.29861110580401e-03,
       6.05760088590183e-03, -3.74209380722371e-03 ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 5.60395452535348e+02, 0., 6.78971433973615e+02, 0.,
       5.61906896002525e+02, 3.80445359749013e+02, 0., 0., 1. ]
D2: !!opencv-matrix
   rows: 1
   cols: 4
   dt: d
   data: [ -3.23453044795e-03, 8.37717838698e-03, -7.26812516856e-03,
       1.6021765127e-03 ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 9.99994e-01, 2.9e-03, -1.9e-03, -2.9013e-03, 9.999955e-01,
       -6.0e-04, 1.89825e-03, 6.05508e-04, 9.99998e-01 ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -1.0e-01, 2.0e-04, 1.0e-03 ]
