# funnel; chain gaps (m): 0.20 0.12 0.45 0.08 0.30 0.37 0.39 0.35 0.39; colours free
name: dead_end-06
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.927, y: 0.016, color: yellow}
  - {x: -1.173, y: 0.558, color: green}
  - {x: -1.345, y: 1.045, color: red}
  - {x: -1.654, y: 1.839, color: yellow}
  - {x: -1.291, y: 2.156, color: yellow}
  - {x: -0.593, y: 2.234, color: yellow}
  - {x: 0.179, y: 2.191, color: green}
  - {x: 0.574, y: 1.502, color: yellow}
  - {x: 0.722, y: 0.765, color: red}
  - {x: 0.995, y: 0.020, color: green}
