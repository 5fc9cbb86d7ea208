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
# k1 k2 p1 p2 k3: the model is OpenCV's own.
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.28000000000000003, 0.089999999999999997, 0.00080000000000000004, -0.00059999999999999995,
       0 ]
vvs_model: brown
# vvs_params: px py u0 v0 k1 k2 p1 p2 k3
vvs_params: !!opencv-matrix
   rows: 1
   cols: 9
   dt: d
   data: [ 601.59999999999991, 603.20000000000005, 323.5, 237.75,
       -0.28000000000000003, 0.089999999999999997, 0.00080000000000000004, -0.00059999999999999995,
       0 ]
