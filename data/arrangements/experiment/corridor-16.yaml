# offset; chain gaps (m): 0.34 0.94 0.44 0.25 0.48 0.16 0.29 0.35 0.54; exit gap(s) at 2
name: corridor-16
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.025, y: -0.016, color: yellow}
  - {x: -1.071, y: 0.724, color: green}
  - {x: -1.580, y: 1.964, color: yellow}
  - {x: -1.433, y: 2.786, color: yellow}
  - {x: -0.784, y: 2.763, color: red}
  - {x: 0.099, y: 2.737, color: yellow}
  - {x: 0.397, y: 2.263, color: green}
  - {x: 0.554, y: 1.591, color: yellow}
  - {x: 0.899, y: 0.921, color: red}
  - {x: 0.915, y: -0.015, color: green}
