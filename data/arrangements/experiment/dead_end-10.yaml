# funnel; chain gaps (m): 0.48 0.50 0.16 0.29 0.15 0.35 0.53 0.29 0.23; colours free
name: dead_end-10
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.762, y: 0.015, color: yellow}
  - {x: -0.904, y: 0.882, color: red}
  - {x: -0.866, y: 1.781, color: green}
  - {x: -0.548, y: 2.245, color: green}
  - {x: 0.141, y: 2.226, color: yellow}
  - {x: 0.689, y: 2.230, color: yellow}
  - {x: 1.432, y: 2.167, color: green}
  - {x: 1.239, y: 1.253, color: red}
  - {x: 0.981, y: 0.611, color: red}
  - {x: 0.859, y: -0.008, color: green}
