# bent; chain gaps (m): 0.33 0.49 0.51 0.17 0.28 0.21 0.99 0.38 0.49; exit gap(s) at 7; colours free
name: corridor-31
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.027, y: 0.016, color: yellow}
  - {x: -1.002, y: 0.742, color: green}
  - {x: -1.235, y: 1.604, color: red}
  - {x: -1.472, y: 2.482, color: green}
  - {x: -1.219, y: 2.990, color: green}
  - {x: -0.543, y: 2.958, color: green}
  - {x: 0.065, y: 2.985, color: green}
  - {x: 0.384, y: 1.627, color: yellow}
  - {x: 0.664, y: 0.900, color: yellow}
  - {x: 0.638, y: 0.011, color: red}
