# straight; chain gaps (m): 0.92 0.28 0.36 0.28 0.24 0.20 0.49 0.19 0.37; exit gap(s) at 1; colours free
name: corridor-25
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.824, y: 0.006, color: yellow}
  - {x: -0.832, y: 1.325, color: green}
  - {x: -0.823, y: 2.000, color: yellow}
  - {x: -0.766, y: 2.760, color: red}
  - {x: -0.089, y: 2.811, color: green}
  - {x: 0.549, y: 2.806, color: yellow}
  - {x: 0.775, y: 2.251, color: green}
  - {x: 0.712, y: 1.366, color: red}
  - {x: 0.752, y: 0.778, color: yellow}
  - {x: 0.730, y: 0.007, color: green}
