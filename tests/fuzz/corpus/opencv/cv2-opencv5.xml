<?xml version="1.0"?>
<opencv_storage>
<image_width>640</image_width>
<image_height>480</image_height>
<camera_matrix type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    8.0012345678901238e+02 0. 3.2050000000000000e+02 0.
    7.8010000000000002e+02 2.4025000000000000e+02 0. 0. 1.</data></camera_matrix>
<distortion_coefficients type_id="opencv-matrix">
  <rows>5</rows>
  <cols>1</cols>
  <dt>d</dt>
  <data>
    -1.0000000000000001e-01 1.0000000000000000e-02
    1.0000000000000000e-04 -2.0000000000000002e-05
    3.3333333333333331e-01</data></distortion_coefficients>
<avg_reprojection_error>1.2300000000000000e-01</avg_reprojection_error>
</opencv_storage>
