# offset; chain gaps (m): 0.37 0.43 0.53 0.20 0.19 0.13 0.35 0.92 0.42; exit gap(s) at 8; colours free
name: corridor-36
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.983, y: -0.019, color: yellow}
  - {x: -0.994, y: 0.750, color: green}
  - {x: -0.619, y: 1.493, color: yellow}
  - {x: -0.458, y: 2.406, color: yellow}
  - {x: -0.014, y: 2.804, color: red}
  - {x: 0.580, y: 2.796, color: red}
  - {x: 1.105, y: 2.782, color: green}
  - {x: 1.231, y: 2.043, color: green}
  - {x: 0.764, y: 0.806, color: red}
  - {x: 0.739, y: -0.013, color: green}
