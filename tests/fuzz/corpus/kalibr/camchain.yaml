cam0:
  camera_model: pinhole
  intrinsics: [900.0, 901.0, 600.0, 400.0]
  distortion_model: radtan
  distortion_coeffs: [-0.20000000000000001, 0.02, 0.0, 0.001]
  resolution: [1200, 800]
  rostopic: /cam0/image_raw
cam1:
  T_cn_cnm1:
  - [0.9796197754130751, -0.030792007839350103, -0.19848664406669242, -1.0]
  - [0.028798831840628838, 0.99950170600031973, -0.012921570611411727, 0.0]
  - [0.19878562046650061, 0.0069420426152479219, 0.98001841061281936, 0.5]
  - [0.0, 0.0, 0.0, 1.0]
  camera_model: pinhole
  intrinsics: [800.0, 801.0, 610.0, 410.0]
  distortion_model: radtan
  distortion_coeffs: [-0.10000000000000001, 0.029999999999999999, 0.001, 0.0]
  resolution: [1200, 800]
  rostopic: /cam1/image_raw
