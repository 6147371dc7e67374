image_width: 1280
image_height: 960
camara_name: "a"
camera_matrix:
  rows: 3
  cols: 3
  data: [1000.5, -0.0, 640.25, 0.0, 1001.0, 480.5, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.10000000000000001, 0.01, 0.001, -0.002, 0.0030000000000000001]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [1000.5, 0.0, 6405, 0.0, 0.0, 1001.0, 480.5, 0.0, 0.0, 0.0, 1.0, 0.0]
