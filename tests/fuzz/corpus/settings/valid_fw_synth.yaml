%YAML:1.0
# FW-ORB-SLAM settings for fw_synth's default camera: 640x360 at 30 fps, a
# pinhole with small radial-tangential distortion (fx = 0.8 * width).
# Every key is documented in config/reference.yaml; absent Stabilizer.*,
# Enhancer.* and System.* keys take their documented defaults.
#
# fw_synth writes the same camera into each rendered sequence as camera.yaml
# (SynthOptions defaults: focal_ratio 0.8, k1 -0.08, k2 0.012, p1 0.0004,
# p2 -0.0003); tests/io/test_rendered_sequence.cc checks that they agree.

Camera.type: "PinHole"

Camera.fx: 512.0
Camera.fy: 512.0
Camera.cx: 319.5
Camera.cy: 179.5

Camera.k1: -0.08
Camera.k2: 0.012
Camera.p1: 0.0004
Camera.p2: -0.0003
Camera.k3: 0.0

Camera.width: 640
Camera.height: 360
Camera.fps: 30
# fw_synth writes BGR PNGs, which ImageSequence delivers as BGR.
Camera.RGB: 0

ORBextractor.nFeatures: 1000
ORBextractor.scaleFactor: 1.2
ORBextractor.nLevels: 8
ORBextractor.iniThFAST: 20
ORBextractor.minThFAST: 7
