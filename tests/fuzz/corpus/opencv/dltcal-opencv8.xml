<?xml version="1.0"?>
<opencv_storage>
<image_width>1280</image_width>
<image_height>960</image_height>
<camera_matrix type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    1000.3333333333334 0 639.5 0 999.10000000000002 479.25 0 0 1</data></camera_matrix>
<distortion_coefficients type_id="opencv-matrix">
  <rows>8</rows>
  <cols>1</cols>
  <dt>d</dt>
  <data>
    -0.12 0.029999999999999999 0.001 -0.0015 0.0040000000000000001 0.050000000000000003 -0.01 0.002</data></distortion_coefficients>
<avg_reprojection_error>0.5</avg_reprojection_error>
</opencv_storage>
