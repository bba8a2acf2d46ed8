# bent; chain gaps (m): 0.50 0.35 0.41 0.25 0.89 0.14 0.47 0.36 0.46; exit gap(s) at 5; colours free
name: corridor-07
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.135, y: -0.008, color: yellow}
  - {x: -1.181, y: 0.890, color: red}
  - {x: -0.987, y: 1.618, color: green}
  - {x: -0.682, y: 2.372, color: green}
  - {x: -0.190, y: 2.800, color: red}
  - {x: 1.095, y: 2.859, color: yellow}
  - {x: 1.432, y: 2.435, color: green}
  - {x: 1.234, y: 1.587, color: red}
  - {x: 1.004, y: 0.859, color: red}
  - {x: 0.989, y: -0.002, color: red}
