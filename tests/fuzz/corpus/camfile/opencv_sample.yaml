%YAML:1.0
---
calibration_time: "Fri Dec 13 14:00:00 2024"
nframes: 2
image_width: 640
image_height: 480
# flags: +fix_k3
flags: 128
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 6.0050000000000000e+02, 0., 3.2025000000000000e+02, 0.,
       6.0175000000000000e+02, 2.4012500000000000e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 8
   cols: 1
   dt: d
   data: [ -2.0000000000000001e-01, 1.0000000000000001e-01,
       1.0000000000000000e-03, -2.0000000000000000e-03, 0., 0., 0., 0. ]
avg_reprojection_error: 2.8000000000000003e-01
extrinsic_parameters: !!opencv-matrix
   rows: 2
   cols: 6
   dt: d
   data: [ 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0. ]
image_points: !!opencv-matrix
   rows: 2
   cols: 3
   dt: "2f"
   data: [ 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0. ]
