# yaml-language-server: $schema=../../../docs/schemas/servo.schema.json
# TowerPro SG90 micro servo, the servo of the small REPY-2 variant.
# Dimensions (mm) from the project's reference digest; ratings are public specs.
name: towerpro-sg90
description: TowerPro SG90 micro servo
body: {width_mm: 12.7, length_mm: 22.7, height_mm: 27.0}
tabs: {height_mm: 15.7, length_mm: 12.0, width_mm: 5.0, thickness_mm: 2.5}
# 2 holes: one per tab, on the centre line (x = 0), y_mm beyond each body end.
holes: {count: 2, radius_mm: 1.1, x_mm: 0.0, y_mm: 2.5}
shaft: {height_mm: 2.5, radius_mm: 2.35, y_mm: 17.0}
horn_distance_mm: 2.9
mass_g: 9.0
# 0.18 N·m at 4.8 V; 60° in 0.10 s.
stall_torque_nm: 0.18
no_load_speed_rad_s: 10.47
default_pcb: skymega-mini
horns:
  - {name: 1-arm, arms: 1, top_height_mm: 1.7, top_radius_mm: 3.6, hub_height_mm: 2.7, hub_radius_mm: 3.6, arm_length_mm: 14.2, arm_tip_radius_mm: 1.8}
  - {name: 2-arm, arms: 2, top_height_mm: 1.7, top_radius_mm: 3.6, hub_height_mm: 2.7, hub_radius_mm: 3.6, arm_length_mm: 15.1, arm_tip_radius_mm: 1.8}
  - {name: 4-arm, arms: 4, top_height_mm: 1.7, top_radius_mm: 4.0, hub_height_mm: 2.7, hub_radius_mm: 3.6, arm_length_mm: 9.5, arm_tip_radius_mm: 1.8}
