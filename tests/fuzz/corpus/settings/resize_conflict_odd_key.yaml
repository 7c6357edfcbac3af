%YAML:1.0
File.version: "1.0"
Camera.type: "PinHole"
Camera1.fx: 500
Camera1.fy: 500
Camera1.cx: 320
Camera1.cy: 240
Camera.width: 640
Camera.height: 480
Camera.newWidth: 0
Camera.imageScale: 0.5
"Odd\tkey\x1b[2J": 1
