%YAML:1.0
# MapMerging section, every value deliberately non-default.
Camera.fx: 500
Camera.fy: 500
Camera.cx: 320
Camera.cy: 240
Camera.width: 640
Camera.height: 480
Camera.fps: 30
MapMerging.enable: 0
MapMerging.windowKeyFrames: 9
MapMerging.weldBAIterations: 6
