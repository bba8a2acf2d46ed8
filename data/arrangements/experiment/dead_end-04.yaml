# offset; chain gaps (m): 0.22 0.26 0.22 0.27 0.47 0.26 0.27 0.47 0.40; colours free
name: dead_end-04
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.960, y: 0.017, color: green}
  - {x: -0.991, y: 0.635, color: red}
  - {x: -0.882, y: 1.287, color: yellow}
  - {x: -0.612, y: 1.848, color: red}
  - {x: -0.185, y: 2.368, color: red}
  - {x: 0.682, y: 2.353, color: red}
  - {x: 1.335, y: 2.277, color: green}
  - {x: 1.225, y: 1.615, color: yellow}
  - {x: 0.975, y: 0.786, color: green}
  - {x: 0.991, y: -0.014, color: red}
