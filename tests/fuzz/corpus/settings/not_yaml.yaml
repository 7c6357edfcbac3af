%YAML:1.0
Camera.fx: 500
  Camera.fy: {a: [1, {b: 2}]
