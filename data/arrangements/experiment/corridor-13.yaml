# straight; chain gaps (m): 0.23 0.45 1.00 0.15 0.23 0.08 0.53 0.33 0.50; exit gap(s) at 3; colours free
name: corridor-13
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.811, y: 0.001, color: red}
  - {x: -0.788, y: 0.633, color: red}
  - {x: -0.812, y: 1.479, color: yellow}
  - {x: -0.756, y: 2.876, color: red}
  - {x: -0.205, y: 2.894, color: yellow}
  - {x: 0.426, y: 2.840, color: green}
  - {x: 0.821, y: 2.561, color: yellow}
  - {x: 0.773, y: 1.628, color: red}
  - {x: 0.814, y: 0.904, color: yellow}
  - {x: 0.777, y: 0.008, color: green}
