%YAML:1.0
---
# vvs camera file (OpenCV FileStorage YAML; cv2.FileStorage reads it).
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 601.59999999999991, 0, 323.5, 0,
       603.20000000000005, 237.75, 0, 0,
       1 ]
# k1 k2 p1 p2 k3: zero.  Model weng (observed -> ideal pixels) has no exact
# OpenCV equivalent; vvs_model and vvs_params hold the calibration.
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0, 0, 0, 0,
       0 ]
vvs_model: weng
# vvs_params: px py u0 v0 Kd g1 g2 g3 g4
vvs_params: !!opencv-matrix
   rows: 1
   cols: 9
   dt: d
   data: [ 601.59999999999991, 603.20000000000005, 323.5, 237.75,
       -4.9999999999999998e-07, 1.5e-06, -9.9999999999999995e-07, 9.9999999999999995e-07,
       -4.9999999999999998e-07 ]
