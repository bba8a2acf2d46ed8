# offset; chain gaps (m): 0.34 0.44 0.22 0.18 0.41 0.35 0.16 0.91 0.45; exit gap(s) at 8; colours free
name: corridor-08
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.022, y: -0.002, color: yellow}
  - {x: -1.137, y: 0.731, color: yellow}
  - {x: -1.526, y: 1.480, color: yellow}
  - {x: -1.606, y: 2.092, color: green}
  - {x: -1.390, y: 2.635, color: yellow}
  - {x: -0.580, y: 2.663, color: green}
  - {x: 0.164, y: 2.617, color: green}
  - {x: 0.355, y: 2.092, color: red}
  - {x: 0.716, y: 0.829, color: green}
  - {x: 0.855, y: -0.014, color: green}
