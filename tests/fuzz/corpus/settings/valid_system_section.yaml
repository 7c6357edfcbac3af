%YAML:1.0
# System section, every value deliberately non-default.
Camera.fx: 500
Camera.fy: 500
Camera.cx: 320
Camera.cy: 240
Camera.width: 640
Camera.height: 480
Camera.fps: 30
System.deterministic: 1
System.seed: 4242
System.useStabilizerRotationPrior: false
System.pipelinePreprocessing: 0
System.pipelineExtraction: 0
System.backgroundThreadNice: 7
System.liveCamera: 1
