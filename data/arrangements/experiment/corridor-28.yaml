# offset; chain gaps (m): 0.25 0.19 0.90 0.25 0.32 0.18 0.35 0.33 0.48; exit gap(s) at 3; colours free
name: corridor-28
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.813, y: 0.014, color: yellow}
  - {x: -0.834, y: 0.666, color: red}
  - {x: -0.917, y: 1.255, color: red}
  - {x: -1.300, y: 2.499, color: green}
  - {x: -0.696, y: 2.738, color: yellow}
  - {x: 0.028, y: 2.735, color: red}
  - {x: 0.336, y: 2.247, color: yellow}
  - {x: 0.559, y: 1.527, color: red}
  - {x: 0.872, y: 0.868, color: red}
  - {x: 0.858, y: -0.011, color: yellow}
