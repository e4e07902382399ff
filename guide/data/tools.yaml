# Tools a maker needs, for the build guide (hormodular.guide.hardware).
#
# drives: the driver each screw kind and size takes, from its standard:
#   iso7380 / iso4762: hexagon socket, key size s (ISO 7380-1 table 1, ISO 4762 table 1)
#   iso7045 / iso7049: cross recess number, type H (ISO 7045 table 1, ISO 7049 table 1)
# Nuts are held with a spanner or nut driver of their width across flats
# (cad/data/fasteners.yaml), which the guide reads from the fastener itself.
drives:
  iso7380: {M2: "hex key 1.3 mm", M2.5: "hex key 1.5 mm", M3: "hex key 2 mm"}
  iso4762: {M2: "hex key 1.5 mm", M2.5: "hex key 2 mm", M3: "hex key 2.5 mm"}
  iso7045: {M2: "cross-recess screwdriver PH0", M2.5: "cross-recess screwdriver PH1", M3: "cross-recess screwdriver PH1"}
  iso7049: {ST2.2: "cross-recess screwdriver PH0", ST2.9: "cross-recess screwdriver PH1"}
# Always needed, whatever the fasteners: tool and what for.
always:
  - {tool: "FDM 3D printer, 0.4 mm nozzle, PLA", for: "the module halves (the print plan's profile: 220 x 220 mm bed)"}
  - {tool: "flush cutters and a deburring knife", for: "removing supports and skirts, cleaning holes"}
  - {tool: "small pliers", for: "holding nuts in their pockets while the screw goes in"}
  - {tool: "computer with hormodular and avrdude (Debian: apt-get install avrdude)", for: "flashing the firmware and uploading the gait"}
  - {tool: "USB-serial cable, 5 V TTL (FTDI)", for: "the board's serial header (in the BOM's shared items)"}
  - {tool: "ISP programmer (USBasp or an Arduino as ISP)", for: "once per board: the bootloader and the brown-out fuse"}
  - {tool: "multimeter", for: "checking the UBEC's output (4.8-6.0 V) before the servos are plugged in"}
