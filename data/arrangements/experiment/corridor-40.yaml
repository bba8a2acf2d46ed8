# offset; chain gaps (m): 0.34 0.53 0.41 0.31 0.31 0.14 0.88 0.46 0.23; exit gap(s) at 7; colours free
name: corridor-40
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.896, y: -0.003, color: red}
  - {x: -0.928, y: 0.734, color: yellow}
  - {x: -1.255, y: 1.606, color: yellow}
  - {x: -1.405, y: 2.399, color: green}
  - {x: -0.809, y: 2.781, color: red}
  - {x: -0.095, y: 2.771, color: green}
  - {x: 0.436, y: 2.662, color: yellow}
  - {x: 0.562, y: 1.393, color: yellow}
  - {x: 0.931, y: 0.611, color: green}
  - {x: 0.905, y: -0.017, color: red}
