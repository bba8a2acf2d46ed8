# offset; chain gaps (m): 1.03 0.19 0.21 0.25 0.43 0.10 0.36 0.48 0.29; exit gap(s) at 1; colours free
name: corridor-20
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.145, y: 0.013, color: green}
  - {x: -1.377, y: 1.426, color: red}
  - {x: -1.523, y: 1.997, color: red}
  - {x: -1.134, y: 2.469, color: green}
  - {x: -0.484, y: 2.459, color: red}
  - {x: 0.342, y: 2.503, color: yellow}
  - {x: 0.753, y: 2.220, color: red}
  - {x: 0.776, y: 1.457, color: green}
  - {x: 1.191, y: 0.680, color: red}
  - {x: 1.146, y: -0.012, color: green}
