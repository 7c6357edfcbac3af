%YAML:1.0
# ORBmatcher section, every value deliberately non-default (tests/config/test_slam_settings.cc).
Camera.fx: 500
Camera.fy: 500
Camera.cx: 320
Camera.cy: 240
Camera.width: 640
Camera.height: 480
Camera.fps: 30
ORBmatcher.highThreshold: 90
ORBmatcher.lowThreshold: 45
ORBmatcher.nnRatio: 0.75
ORBmatcher.pairNnRatio: 0.85
ORBmatcher.checkOrientation: 0
ORBmatcher.rotationSecondaryRatio: 0.2
ORBmatcher.maxViewingAngleDeg: 55
ORBmatcher.minDistanceMargin: 0.75
ORBmatcher.maxDistanceMargin: 1.25
ORBmatcher.frontalViewCos: 0.997
ORBmatcher.frontalRadiusPx: 3
ORBmatcher.obliqueRadiusPx: 5
ORBmatcher.fuseChi2: 6.5
ORBmatcher.epipolarChi2: 4.5
ORBmatcher.epipoleMinDistancePx: 12
ORBmatcher.triangulationKeypointsPerCell: 3
