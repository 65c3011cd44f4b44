<?xml version="1.0"?>
<opencv_storage>
<image_width>640</image_width>
<image_height>480</image_height>
<model>mei</model>
<K1 type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    700. 0. 320. 0. 700. 240. 0. 0. 1.</data></K1>
<D1 type_id="opencv-matrix">
  <rows>«</rows>
  <cols>4</cols>
  <dt>d</dt>
  <data>
    -0.1 0.02 0.001 -0.0005</data></D1>
<xi1>1.2</xi1>
<K2 type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    701. 0. 321. 0. 699. 239. 0. 0. 1.</data></K2>
<D2>-0.1 0.02 0.001 -0.0005</D2>
<xi2>1.1</xi2>
<R type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    1. 0. 0. 0. 1. 0. 0. 0. 1.</data></R>
<T>-0.12 0. 0.</T>
</opencv_storage>
