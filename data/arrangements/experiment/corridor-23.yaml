# bent; chain gaps (m): 0.27 0.43 0.41 0.22 0.21 0.34 0.15 0.98 0.20; exit gap(s) at 8; colours free
name: corridor-23
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.879, y: -0.007, color: red}
  - {x: -0.889, y: 0.659, color: green}
  - {x: -0.720, y: 1.468, color: green}
  - {x: -0.469, y: 2.243, color: yellow}
  - {x: 0.084, y: 2.530, color: green}
  - {x: 0.694, y: 2.488, color: green}
  - {x: 1.432, y: 2.464, color: red}
  - {x: 1.375, y: 1.918, color: yellow}
  - {x: 1.034, y: 0.583, color: red}
  - {x: 1.060, y: -0.016, color: green}
