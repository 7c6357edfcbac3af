%YAML:1.0
Camera.type: "Fisheye"
Camera.fx: 500
Camera.fy: 500
Camera.cx: 320
Camera.cy: 240
Camera.width: 640
Camera.height: 480
Camera.k1: !!opencv-matrix
   rows: 1
   cols: 1
   dt: d
   data: [ 0.1 ]
