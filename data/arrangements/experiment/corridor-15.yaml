# bent; chain gaps (m): 0.33 0.53 0.23 0.10 0.13 0.30 0.27 0.96 0.15; exit gap(s) at 8; colours free
name: corridor-15
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.660, y: 0.003, color: green}
  - {x: -0.633, y: 0.737, color: red}
  - {x: -0.242, y: 1.581, color: green}
  - {x: 0.021, y: 2.152, color: green}
  - {x: 0.465, y: 2.386, color: red}
  - {x: 0.995, y: 2.366, color: yellow}
  - {x: 1.684, y: 2.460, color: yellow}
  - {x: 1.538, y: 1.806, color: yellow}
  - {x: 1.012, y: 0.557, color: yellow}
  - {x: 1.020, y: 0.008, color: yellow}
