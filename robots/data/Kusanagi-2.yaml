# yaml-language-server: $schema=../../docs/schemas/robot.schema.json
# hormodular robot description (format: docs/robots.md)
name: Kusanagi-2
metadata:
  description: 'straight pitch-pitch snake of 2 modules: front of module i on the back of module i+1, all hinge axes parallel'
  origin: OpenRAVE model openmr models/REPY-2.0/Kusanagi-2.robot.xml (geometry only)
modules:
- {index: 0, roll: 0, pitch: 0, yaw: 0}
- {index: 1, roll: 0, pitch: 0, yaw: 0}
links:
- {module: 0, connector: front, remote_module: 1, remote_connector: back}
