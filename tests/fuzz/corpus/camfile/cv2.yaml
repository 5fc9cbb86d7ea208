%YAML:1.0
---
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 8.0012345678901238e+02, 0., 3.2050000000000000e+02, 0.,
       8.0125000000000000e+02, 2.4075000000000000e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -2.0000000000000001e-01, 5.0000000000000003e-02,
       1.0000000000000000e-03, -5.0000000000000001e-04, 0. ]
avg_reprojection_error: 1.2300000000000000e-01
dist8: !!opencv-matrix
   rows: 8
   cols: 1
   dt: d
   data: [ 0., 0., 0., 0., 0., 0., 0., 0. ]
fmat: !!opencv-matrix
   rows: 3
   cols: 3
   dt: f
   data: [ 1.50000000e+00, 0., 0., 0., 1.50000000e+00, 0., 0., 0.,
       1.50000000e+00 ]
# a comment
name: hello world
