# offset; chain gaps (m): 0.26 0.26 0.39 0.21 0.42 0.50 0.10 0.91 0.42; exit gap(s) at 8
name: corridor-20
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.070, y: 0.009, color: green}
  - {x: -0.990, y: 0.662, color: green}
  - {x: -0.585, y: 1.180, color: green}
  - {x: -0.321, y: 1.922, color: red}
  - {x: 0.013, y: 2.435, color: green}
  - {x: 0.829, y: 2.401, color: yellow}
  - {x: 1.724, y: 2.461, color: yellow}
  - {x: 1.827, y: 1.976, color: green}
  - {x: 1.295, y: 0.779, color: red}
  - {x: 1.106, y: -0.017, color: yellow}
