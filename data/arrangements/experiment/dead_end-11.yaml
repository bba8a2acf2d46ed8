# bent; chain gaps (m): 0.32 0.17 0.33 0.26 0.25 0.34 0.46 0.34 0.24; colours free
name: dead_end-11
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.980, y: -0.011, color: red}
  - {x: -0.984, y: 0.712, color: green}
  - {x: -0.907, y: 1.281, color: red}
  - {x: -0.680, y: 1.980, color: green}
  - {x: -0.089, y: 2.278, color: green}
  - {x: 0.559, y: 2.233, color: yellow}
  - {x: 1.300, y: 2.208, color: yellow}
  - {x: 1.099, y: 1.375, color: green}
  - {x: 0.983, y: 0.648, color: red}
  - {x: 0.978, y: 0.010, color: red}
