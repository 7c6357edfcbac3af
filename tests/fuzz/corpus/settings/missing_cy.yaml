%YAML:1.0
Camera.fx: 500
Camera.fy: 500
Camera.cx: 320
Camera.width: 640
Camera.height: 480
