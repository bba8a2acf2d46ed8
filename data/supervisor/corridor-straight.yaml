# make run's default: a straight corridor, 0.80 m between the rows' surfaces, open at the far end
name: corridor-straight
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.600, y: 0.500, color: red}
  - {x: -0.600, y: 1.100, color: green}
  - {x: -0.600, y: 1.700, color: yellow}
  - {x: 0.600, y: 0.500, color: yellow}
  - {x: 0.600, y: 1.100, color: red}
  - {x: 0.600, y: 1.700, color: green}
