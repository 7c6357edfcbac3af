%YAML:1.0
# LoopClosing section, every value deliberately non-default.
Camera.fx: 500
Camera.fy: 500
Camera.cx: 320
Camera.cy: 240
Camera.width: 640
Camera.height: 480
Camera.fps: 30
LoopClosing.enable: 0
LoopClosing.minMapKeyFrames: 12
LoopClosing.minKeyFramesSinceLoop: 7
LoopClosing.consistentKeyFrames: 4
LoopClosing.bowNNRatio: 0.8
LoopClosing.minBowMatches: 25
LoopClosing.verifyCovisibles: 3
LoopClosing.ransacIterations: 200
LoopClosing.chi2Threshold: 7.5
LoopClosing.minSim3Inliers: 18
LoopClosing.minRefinedInliers: 22
LoopClosing.searchRadiusFactor: 8
LoopClosing.minTotalMatches: 45
LoopClosing.fuseRadiusFactor: 3
LoopClosing.essentialMinWeight: 90
LoopClosing.poseGraphIterations: 15
LoopClosing.globalBA: 1
LoopClosing.globalBAIterations: 7
