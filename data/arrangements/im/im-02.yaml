# funnel; chain gaps (m): 0.17 0.43 0.48 0.37 0.14 0.13 0.28 0.38 0.22
name: im-02
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.193, y: -0.001, color: green}
  - {x: -0.969, y: 0.519, color: green}
  - {x: -0.630, y: 1.282, color: yellow}
  - {x: -0.387, y: 2.128, color: green}
  - {x: 0.382, y: 2.212, color: yellow}
  - {x: 0.923, y: 2.178, color: red}
  - {x: 1.435, y: 2.044, color: green}
  - {x: 1.275, y: 1.385, color: yellow}
  - {x: 1.154, y: 0.618, color: red}
  - {x: 1.006, y: 0.011, color: yellow}
