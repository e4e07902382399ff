# yaml-language-server: $schema=../../docs/schemas/robot.schema.json
# hormodular robot description (format: docs/robots.md)
name: Test-2
metadata:
  description: 'the two-module test robot: front of module 0 on the back of module 1'
  origin: original hormodular data/test/Test_robot2.xml
modules:
- {index: 0, roll: 0, pitch: 0, yaw: 0}
- {index: 1, roll: 0, pitch: 0, yaw: 0}
links:
- {module: 0, connector: front, remote_module: 1, remote_connector: back}
