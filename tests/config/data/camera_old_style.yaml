%YAML:1.0
# Camera section, old ORB-SLAM3 key style, every value deliberately non-default
# (test_settings.cc checks each one).
Camera.type: "PinHole"
Camera.fx: 811.5
Camera.fy: 809.25
Camera.cx: 655.75
Camera.cy: 351.5
Camera.k1: -0.081
Camera.k2: 0.0125
Camera.p1: 0.0007
Camera.p2: -0.0004
Camera.k3: -0.0021
Camera.width: 1280
Camera.height: 720
Camera.imageScale: 0.5
Camera.fps: 24.5
Camera.RGB: 1
