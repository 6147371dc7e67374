<?xml version="1.0"?>
<opencv_storage>
<a><_><b type_id="opencv-matrix">1</b></_></a>
<image_width>640</image_width><image_height>480</image_height>
</opencv_storage>
