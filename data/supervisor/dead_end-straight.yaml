# the straight corridor closed by a back wall (gaps 0.20 m): a dead end
name: dead_end-straight
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.600, y: 0.500, color: red}
  - {x: -0.600, y: 1.100, color: green}
  - {x: -0.600, y: 1.700, color: yellow}
  - {x: 0.000, y: 1.700, color: red}
  - {x: 0.600, y: 0.500, color: yellow}
  - {x: 0.600, y: 1.100, color: red}
  - {x: 0.600, y: 1.700, color: green}
