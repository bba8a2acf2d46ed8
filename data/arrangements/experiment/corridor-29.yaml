# straight; chain gaps (m): 0.26 1.03 0.09 0.18 0.44 0.14 0.46 0.12 0.29; exit gap(s) at 2
name: corridor-29
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.833, y: 0.007, color: green}
  - {x: -0.839, y: 0.667, color: red}
  - {x: -0.794, y: 2.092, color: yellow}
  - {x: -0.613, y: 2.550, color: red}
  - {x: -0.033, y: 2.571, color: yellow}
  - {x: 0.803, y: 2.623, color: yellow}
  - {x: 0.909, y: 2.089, color: green}
  - {x: 0.919, y: 1.226, color: yellow}
  - {x: 0.942, y: 0.702, color: red}
  - {x: 0.922, y: 0.017, color: green}
