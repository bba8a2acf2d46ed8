# funnel; chain gaps (m): 0.40 0.26 0.52 0.12 0.32 0.08 0.39 0.28 0.44; colours free
name: dead_end-02
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.898, y: -0.008, color: yellow}
  - {x: -1.008, y: 0.785, color: red}
  - {x: -1.173, y: 1.424, color: red}
  - {x: -1.323, y: 2.328, color: red}
  - {x: -0.839, y: 2.523, color: red}
  - {x: -0.124, y: 2.499, color: green}
  - {x: 0.313, y: 2.295, color: red}
  - {x: 0.487, y: 1.522, color: yellow}
  - {x: 0.523, y: 0.841, color: red}
  - {x: 0.639, y: 0.005, color: red}
