%YAML:1.0
# ORBextractor section, every value deliberately non-default.
Camera.fx: 500
Camera.fy: 500
Camera.cx: 320
Camera.cy: 240
Camera.width: 640
Camera.height: 480
Camera.fps: 30
ORBextractor.nFeatures: 2345
ORBextractor.scaleFactor: 1.35
ORBextractor.nLevels: 6
ORBextractor.iniThFAST: 17
ORBextractor.minThFAST: 5
