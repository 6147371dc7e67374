%YAML 1.1
---
image_width: 1280
image_height: 960
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [1000.3333333333334, 0, 639.5, 0, 999.10000000000002, 479.25, 0, 0, 1]
distortion_coefficients: !!opencv-matrix
   rows: 8
   cols: 1
   dt: d
   data: [-0.12, 0.029999999999999999, 0.001, -0.0015, 0.0040000000000000001, 0.050000000000000003, -0.01, 0.002]
