# bent; chain gaps (m): 0.49 0.51 0.15 0.26 0.48 0.31 0.55 0.88 0.18; exit gap(s) at 8
name: corridor-27
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.923, y: -0.002, color: red}
  - {x: -0.857, y: 0.881, color: green}
  - {x: -0.476, y: 1.706, color: green}
  - {x: -0.279, y: 2.215, color: yellow}
  - {x: 0.225, y: 2.641, color: green}
  - {x: 1.099, y: 2.687, color: yellow}
  - {x: 1.812, y: 2.666, color: yellow}
  - {x: 1.472, y: 1.783, color: red}
  - {x: 0.989, y: 0.603, color: yellow}
  - {x: 0.985, y: 0.019, color: red}
