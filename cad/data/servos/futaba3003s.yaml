# yaml-language-server: $schema=../../../docs/schemas/servo.schema.json
# Futaba S3003 standard hobby servo, the servo of the original REPY-2.1 module.
# Dimensions (mm) from the project's reference digest; ratings are public specs.
name: futaba3003s
description: Futaba S3003 standard servo
body: {width_mm: 20.5, length_mm: 40.5, height_mm: 37.7}
# height: servo bottom face to the underside of the tabs; length: across the
# body width; width: how far each tab reaches beyond a body end.
tabs: {height_mm: 26.6, length_mm: 20.0, width_mm: 7.5, thickness_mm: 4.0}
# 4 holes: two per tab at x = +-x_mm, y_mm beyond each body end.
holes: {count: 4, radius_mm: 2.25, x_mm: 5.0, y_mm: 3.0}
# y_mm: shaft centre measured from the body end farther from the shaft.
shaft: {height_mm: 4.3, radius_mm: 3.0, y_mm: 30.0}
# Height of the horn's disc underside (top of its hub) above the servo top face.
horn_distance_mm: 4.2
mass_g: 37.2
# 0.40 N·m is the 6 V stall torque (the original simulation's 0.4 N·m);
# 4.55 rad/s = 60° in 0.23 s at 4.8 V (the original simulation used 4.5 rad/s).
stall_torque_nm: 0.40
no_load_speed_rad_s: 4.55
default_pcb: skymega
horns:
  - {name: round, arms: 0, top_height_mm: 2.2, top_radius_mm: 10.5, hub_height_mm: 4.1, hub_radius_mm: 4.05}
  - {name: 2-arm, arms: 2, top_height_mm: 2.2, top_radius_mm: 6.25, hub_height_mm: 4.1, hub_radius_mm: 4.05, arm_length_mm: 16.5, arm_tip_radius_mm: 2.5}
  - {name: 4-arm, arms: 4, top_height_mm: 2.2, top_radius_mm: 6.75, hub_height_mm: 4.1, hub_radius_mm: 4.05, arm_length_mm: 15.75, arm_tip_radius_mm: 2.25}
  - {name: 6-arm, arms: 6, top_height_mm: 2.2, top_radius_mm: 7.5, hub_height_mm: 4.1, hub_radius_mm: 4.05, arm_length_mm: 13.25, arm_tip_radius_mm: 2.5}
