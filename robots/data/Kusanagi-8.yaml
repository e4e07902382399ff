# yaml-language-server: $schema=../../docs/schemas/robot.schema.json
# hormodular robot description (format: docs/robots.md)
name: Kusanagi-8
metadata:
  description: 'straight pitch-pitch snake of 8 modules: front of module i on the back of module i+1, all hinge axes parallel'
  origin: OpenRAVE model openmr models/REPY-2.0/Kusanagi-8.robot.xml (geometry only)
modules:
- {index: 0, roll: 0, pitch: 0, yaw: 0}
- {index: 1, roll: 0, pitch: 0, yaw: 0}
- {index: 2, roll: 0, pitch: 0, yaw: 0}
- {index: 3, roll: 0, pitch: 0, yaw: 0}
- {index: 4, roll: 0, pitch: 0, yaw: 0}
- {index: 5, roll: 0, pitch: 0, yaw: 0}
- {index: 6, roll: 0, pitch: 0, yaw: 0}
- {index: 7, roll: 0, pitch: 0, yaw: 0}
links:
- {module: 0, connector: front, remote_module: 1, remote_connector: back}
- {module: 1, connector: front, remote_module: 2, remote_connector: back}
- {module: 2, connector: front, remote_module: 3, remote_connector: back}
- {module: 3, connector: front, remote_module: 4, remote_connector: back}
- {module: 4, connector: front, remote_module: 5, remote_connector: back}
- {module: 5, connector: front, remote_module: 6, remote_connector: back}
- {module: 6, connector: front, remote_module: 7, remote_connector: back}
