%YAML:1.0
Camera.fx: "five hundred"
Camera.fy: [1, 2]
Camera.cx: 320
Camera.cy: 240
Camera.width: 640.5
Camera.height: -480
Camera.fps: .nan
ORBextractor.nLevels: 1e10
System.seed: true
