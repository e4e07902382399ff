# yaml-language-server: $schema=../../docs/schemas/robot.schema.json
# hormodular robot description (format: docs/robots.md)
name: MultiDof-7-tripod
metadata:
  description: 'tripod of 7 modules: head 0 with three 2-DOF limbs (thesis fig. 5.6)'
  origin: original hormodular data/robots/MultiDof-7-tripod.xml
modules:
- {index: 0, roll: 0, pitch: 0, yaw: 180}
- {index: 1, roll: 0, pitch: 90, yaw: 0}
- {index: 2, roll: 270, pitch: 0, yaw: 90}
- {index: 3, roll: 90, pitch: 0, yaw: 270}
- {index: 4, roll: 0, pitch: 0, yaw: 0}
- {index: 5, roll: 270, pitch: 0, yaw: 0}
- {index: 6, roll: 90, pitch: 0, yaw: 0}
links:
- {module: 0, connector: right, remote_module: 2, remote_connector: back}
- {module: 0, connector: back, remote_module: 1, remote_connector: back}
- {module: 0, connector: left, remote_module: 3, remote_connector: back}
- {module: 1, connector: front, remote_module: 4, remote_connector: back}
- {module: 2, connector: front, remote_module: 5, remote_connector: back}
- {module: 3, connector: front, remote_module: 6, remote_connector: back}
