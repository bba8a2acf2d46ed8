# offset; chain gaps (m): 0.39 0.20 0.25 0.16 0.46 0.31 0.42 0.35 0.18; colours free
name: dead_end-20
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.024, y: -0.011, color: green}
  - {x: -1.037, y: 0.779, color: green}
  - {x: -0.697, y: 1.270, color: yellow}
  - {x: -0.493, y: 1.891, color: green}
  - {x: -0.018, y: 2.190, color: red}
  - {x: 0.844, y: 2.209, color: yellow}
  - {x: 1.533, y: 2.043, color: red}
  - {x: 1.315, y: 1.256, color: green}
  - {x: 1.010, y: 0.576, color: green}
  - {x: 0.961, y: 0.001, color: green}
