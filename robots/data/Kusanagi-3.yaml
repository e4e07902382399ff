# yaml-language-server: $schema=../../docs/schemas/robot.schema.json
# hormodular robot description (format: docs/robots.md)
name: Kusanagi-3
metadata:
  description: 'straight pitch-pitch snake of 3 modules: front of module i on the back of module i+1, all hinge axes parallel'
  origin: OpenRAVE model openmr models/REPY-2.0/Kusanagi-3.robot.xml (geometry only)
modules:
- {index: 0, roll: 0, pitch: 0, yaw: 0}
- {index: 1, roll: 0, pitch: 0, yaw: 0}
- {index: 2, roll: 0, pitch: 0, yaw: 0}
links:
- {module: 0, connector: front, remote_module: 1, remote_connector: back}
- {module: 1, connector: front, remote_module: 2, remote_connector: back}
