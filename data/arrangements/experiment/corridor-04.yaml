# offset; chain gaps (m): 0.24 0.21 0.33 0.25 0.48 0.36 0.09 0.87 0.45; exit gap(s) at 8; colours free
name: corridor-04
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.907, y: 0.009, color: green}
  - {x: -0.910, y: 0.650, color: yellow}
  - {x: -0.676, y: 1.218, color: yellow}
  - {x: -0.242, y: 1.809, color: green}
  - {x: -0.018, y: 2.416, color: red}
  - {x: 0.864, y: 2.470, color: yellow}
  - {x: 1.628, y: 2.475, color: red}
  - {x: 1.719, y: 1.993, color: red}
  - {x: 1.154, y: 0.856, color: red}
  - {x: 1.113, y: 0.009, color: green}
