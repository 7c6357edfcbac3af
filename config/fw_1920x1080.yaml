%YAML:1.0
# FW-ORB-SLAM settings for the paper's camera: 1920x1080 colour frames from
# the U-Dove flapping-wing robot (paper Sec. IV, Table II).
#
# The paper publishes no calibration: the intrinsics below are a nominal
# ~64 degree horizontal field of view (fx = 0.8 * width) with the principal
# point at the centre and no distortion. Replace them with your calibration.
# Every key is documented in config/reference.yaml.

File.version: "1.0"

Camera.type: "PinHole"

Camera1.fx: 1536.0
Camera1.fy: 1536.0
Camera1.cx: 959.5
Camera1.cy: 539.5

Camera1.k1: 0.0
Camera1.k2: 0.0
Camera1.p1: 0.0
Camera1.p2: 0.0

Camera.width: 1920
Camera.height: 1080
# The paper reaches 15 FPS on a Jetson by reducing the image size (Sec. IV-D):
# uncomment to process 960x540 frames (the intrinsics are scaled to match).
#Camera.newWidth: 960
#Camera.newHeight: 540

Camera.fps: 30
Camera.RGB: 0

# More features than ORB-SLAM3's 1000: a 1080p frame has four times the area
# of the 640x480 images those defaults were tuned for.
ORBextractor.nFeatures: 2000
ORBextractor.scaleFactor: 1.2
ORBextractor.nLevels: 8
ORBextractor.iniThFAST: 20
ORBextractor.minThFAST: 7

System.deterministic: 0
System.seed: 0
System.useStabilizerRotationPrior: 1

# The front-end (paper Sec. III.B-C). Only the stage switches are listed; the
# other Stabilizer.* and Enhancer.* keys take the defaults documented in
# config/reference.yaml (tuned on 640x360 to 1920x1080 renders).
Stabilizer.enable: 1
Enhancer.enable: 1
Enhancer.color_balance: 1
