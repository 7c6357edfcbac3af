%YAML:1.0
# Camera section, File.version 1.0, KannalaBrandt8 fisheye, resized with
# Camera.newWidth/newHeight; every value deliberately non-default.
File.version: "1.0"
Camera.type: "KannalaBrandt8"
Camera1.fx: 380.5
Camera1.fy: 379.75
Camera1.cx: 511.25
Camera1.cy: 384.5
Camera1.k1: 0.021
Camera1.k2: -0.0042
Camera1.k3: 0.0013
Camera1.k4: -0.00021
Camera.width: 1024
Camera.height: 768
Camera.newWidth: 640
Camera.newHeight: 480
Camera.fps: 15
Camera.RGB: 0
