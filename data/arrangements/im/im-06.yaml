# funnel; chain gaps (m): 0.33 0.48 0.20 0.35 0.39 0.19 0.29 0.41 0.24
name: im-06
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.163, y: 0.014, color: yellow}
  - {x: -1.045, y: 0.731, color: yellow}
  - {x: -0.694, y: 1.533, color: yellow}
  - {x: -0.580, y: 2.119, color: green}
  - {x: 0.092, y: 2.463, color: yellow}
  - {x: 0.885, y: 2.473, color: red}
  - {x: 1.344, y: 2.104, color: red}
  - {x: 1.258, y: 1.423, color: yellow}
  - {x: 1.163, y: 0.619, color: red}
  - {x: 1.098, y: -0.017, color: red}
