# SkyMegaSMD-style control board: the one description the schematic, the board and the BOM
# are generated from.
#
# Sources: thesis section 4.2.3 (split servo supply, capacitor beside each servo header,
# LDO, headers, LEDs), appendix A (parts list, quantities, MPNs: `thesis_line` is the
# line number there), the reference digest (firmware pins: servos D8 D9 D10 D11 A0 A1 A2 A3,
# LED D13, I2C A4/A5, 57600 baud serial).
#
# Placement `at: [x_mm, y_mm, rotation_deg]` is in board coordinates: origin at the board
# centre, +x right, +y up (toward the top edge), rotation counter-clockwise. Every symbol pin
# is listed in `pins` with its net; `NC` marks a pin left unconnected on purpose.
# `symbol` and `footprint` name parts of the KiCad 9 libraries; the generator copies them
# into the project library `hormodular`.
name: skymega_smd
title: SkyMegaSMD-style hormodular control board
revision: "1.0"
# Electrical intent: what the copper must carry. The generator turns it into KiCad net
# classes, custom design rules (hormodular.kicad_dru) and track widths; tests check the
# routed board against it.
electrical:
  copper_oz: 1.0                  # outer layers, 35 um (the standard prototype order)
  max_temperature_rise_c: 20      # IPC-2221 external-layer track sizing
  input_voltage_v: [4.8, 6.0]     # the servos' range (UBEC set to 5 or 6 V); printed on the board
  input_voltage_abs_max_v: 16     # every part on a supply input survives this (C7, C17/C18, U2)
  servo:
    class: futaba3003s            # hormodular.cad servo of the REPY-2.1 module
    # Futaba publishes no stall current; 1 A at 6 V is the usual measured figure for
    # standard-size analogue servos of its class (0.40 N m stall torque).
    stall_current_a: 1.0
  supplies:                       # split supply as in the thesis: connector, servos, nets in order
    A: {connector: J1, servos: 4, nets: [VA_IN, VA_FUSED, VSERVO_A]}
    B: {connector: J2, servos: 4, nets: [VB_IN, VB_FUSED, VSERVO_B]}
  mounting_hole_keepout_mm: 8.0   # diameter kept free of copper around each screw (M3 head + washer)
# Net classes: a supply class takes its design current from `supplies`; others state it.
# Width = IPC-2221 width for the current at the temperature rise, rounded up to 0.1 mm,
# and never below `min_width_mm`.
net_classes:
  Servo_A: {supply: A}
  Servo_B: {supply: B}
  Logic_power: {nets: [VIN, +5V], current_a: 0.15, min_width_mm: 0.4}
# Copper pours (board mm, rectangles [x0, y0, x1, y1], unions per net). The servo supplies
# are pours on the top layer, the ground plane fills the bottom; the crystal sits in a
# top-layer ground guard. Other nets' tracks keep out of a pour's rectangles.
pours:
  - {net: VSERVO_A, layer: F.Cu, name: servo supply A, admits: [LED_PWR_A],
     rects: [[-10.2, -21.2, 11.2, -12.45], [-9.9, -23.9, -4.3, -20.0]]}
  - {net: VSERVO_B, layer: F.Cu, name: servo supply B, admits: [LED_PWR_B],
     rects: [[13.05, -10.6, 20.4, 9.3], [20.4, -9.6, 25.3, 9.3]]}
  - {net: GND, layer: F.Cu, name: crystal guard, admits: [XTAL1, XTAL2],
     rects: [[-13.4, -7.0, -8.4, 3.6], [-8.4, -5.0, -7.15, 3.0]]}
# Free silkscreen texts (board mm, rotation): what goes into each power input.
silk:
  - {text: "A 4.8-6V", at: [-13.5, -20.1, 0]}
  - {text: "B 4.8-6V", at: [14.0, -20.6, 0]}
parts:
  U1:
    symbol: MCU_Microchip_ATmega:ATmega328P-A
    footprint: Package_QFP:TQFP-32_7x7mm_P0.8mm
    value: ATmega328P-AU
    mpn: ATMEGA328P-AU
    manufacturer: Microchip
    thesis_line: "1.2.5"
    description: 8-bit AVR microcontroller, 32 KB flash, TQFP-32
    at: [0, 2, 0]
    pins:
      "1": NC        # PD3
      "2": NC        # PD4
      "3": GND
      "4": +5V
      "5": GND
      "6": +5V
      "7": XTAL1
      "8": XTAL2
      "9": NC        # PD5
      "10": NC       # PD6
      "11": NC       # PD7
      "12": SERVO1   # PB0 = D8
      "13": SERVO2   # PB1 = D9
      "14": SERVO3   # PB2 = D10
      "15": SERVO4   # PB3 = D11 = MOSI
      "16": MISO     # PB4 = D12
      "17": SCK      # PB5 = D13 = user LED
      "18": +5V      # AVCC
      "19": NC       # ADC6
      "20": AREF     # AREF, 100 nF to GND (C19)
      "21": GND
      "22": NC       # ADC7
      "23": SERVO5   # PC0 = A0
      "24": SERVO6   # PC1 = A1
      "25": SERVO7   # PC2 = A2
      "26": SERVO8   # PC3 = A3
      "27": SDA      # PC4 = A4
      "28": SCL      # PC5 = A5
      "29": RESET
      "30": RXD      # PD0 = D0
      "31": TXD      # PD1 = D1
      "32": BUTTON   # PD2 = D2, user button (internal pull-up)
  U2:
    symbol: Regulator_Linear:MIC5205-5.0YM5
    footprint: Package_TO_SOT_SMD:SOT-23-5
    value: MIC5205-5.0
    mpn: MIC5205-5.0YM5-TR
    manufacturer: Microchip
    thesis_line: "1.2.14"
    description: 5 V 150 mA low-dropout regulator for the logic supply
    at: [-17, -3, 0]
    pins: {"1": VIN, "2": GND, "3": VIN, "4": NC, "5": +5V}
  Y1:
    symbol: Device:Crystal
    footprint: Crystal:Crystal_SMD_5032-2Pin_5.0x3.2mm
    value: 16MHz
    mpn: 7A-16.000MAAJ-T
    manufacturer: TXC
    thesis_line: "1.2.12"
    description: 16.000 MHz crystal, 30 ppm, 5.0 x 3.2 mm
    at: [-9.3, -1.3, 90]
    pins: {"1": XTAL2, "2": XTAL1}
  C1:
    symbol: Device:C
    footprint: Capacitor_SMD:C_0603_1608Metric
    value: 27pF
    mpn: C0603C270J5GACTU
    manufacturer: KEMET
    thesis_line: "1.2.10"
    description: crystal load capacitor, 50 V C0G 0603
    at: [-9.6, 2.7, 0]
    pins: {"1": GND, "2": XTAL1}
  C2:
    symbol: Device:C
    footprint: Capacitor_SMD:C_0603_1608Metric
    value: 27pF
    mpn: C0603C270J5GACTU
    manufacturer: KEMET
    thesis_line: "1.2.10"
    description: crystal load capacitor, 50 V C0G 0603
    at: [-9, -6, 90]
    pins: {"1": GND, "2": XTAL2}
  C3:
    symbol: Device:C
    footprint: Capacitor_SMD:C_0402_1005Metric
    value: 100nF
    mpn: C0402C104K4RACTU
    manufacturer: KEMET
    thesis_line: "1.2.8"
    description: decoupling of VCC (pin 4), 16 V X7R 0402 (within 2 mm of the pins)
    at: [-6.15, 2.8, 0]
    pins: {"1": GND, "2": +5V}
  C4:
    symbol: Device:C
    footprint: Capacitor_SMD:C_0402_1005Metric
    value: 100nF
    mpn: C0402C104K4RACTU
    manufacturer: KEMET
    thesis_line: "1.2.8"
    description: decoupling of VCC (pin 6), 16 V X7R 0402 (within 2 mm of the pins)
    at: [-6.15, 1.2, 0]
    pins: {"1": GND, "2": +5V}
  C5:
    symbol: Device:C
    footprint: Capacitor_SMD:C_0402_1005Metric
    value: 100nF
    mpn: C0402C104K4RACTU
    manufacturer: KEMET
    thesis_line: "1.2.8"
    description: decoupling of AVCC (pin 18), 16 V X7R 0402 (fits between the pins)
    at: [6.15, 0.5, 180]
    pins: {"1": GND, "2": +5V}
  C6:
    symbol: Device:C
    footprint: Capacitor_SMD:C_0603_1608Metric
    value: 100nF
    mpn: C0603C104K3RACTU
    manufacturer: KEMET
    thesis_line: "1.2.8"
    description: auto-reset coupling from the serial adapter's DTR line, 25 V X7R 0603
    at: [-2.6, 11, 0]
    pins: {"1": DTR, "2": RESET}
  C7:
    symbol: Device:C_Polarized
    footprint: Capacitor_Tantalum_SMD:CP_EIA-3216-18_Kemet-A
    value: 10uF
    mpn: T491A106K016AT
    manufacturer: KEMET
    thesis_line: "1.2.11"
    description: LDO input capacitor, 16 V tantalum 1206 (the input may reach 8.4 V)
    at: [-17, -6.2, 0]
    pins: {"1": VIN, "2": GND}
  C8:
    symbol: Device:C_Polarized
    footprint: Capacitor_Tantalum_SMD:CP_EIA-3216-18_Kemet-A
    value: 10uF
    mpn: F931A106MAA
    manufacturer: Nichicon
    thesis_line: "1.2.11"
    description: LDO output capacitor, 10 V tantalum 1206
    at: [-17, 0.2, 180]
    pins: {"1": +5V, "2": GND}
  C9:
    symbol: Device:C
    footprint: Capacitor_SMD:C_0603_1608Metric
    value: 1uF
    mpn: C0603C105Z8VACTU
    manufacturer: KEMET
    thesis_line: "1.2.9"
    description: servos 1-2 supply capacitor (one per header pair), 10 V 0603
    at: [-1.65, -14.3, 90]
    pins: {"1": GND, "2": VSERVO_A}
  C10:
    symbol: Device:C
    footprint: Capacitor_SMD:C_0603_1608Metric
    value: 1uF
    mpn: C0603C105Z8VACTU
    manufacturer: KEMET
    thesis_line: "1.2.9"
    description: servos 3-4 supply capacitor (one per header pair), 10 V 0603
    at: [-0.05, -14.3, 90]
    pins: {"1": GND, "2": VSERVO_A}
  C11:
    symbol: Device:C
    footprint: Capacitor_SMD:C_0603_1608Metric
    value: 1uF
    mpn: C0603C105Z8VACTU
    manufacturer: KEMET
    thesis_line: "1.2.9"
    description: servos 5-6 supply capacitor (one per header pair), 10 V 0603
    at: [13.5, 0.9, 0]
    pins: {"1": VSERVO_B, "2": GND}
  C12:
    symbol: Device:C
    footprint: Capacitor_SMD:C_0603_1608Metric
    value: 1uF
    mpn: C0603C105Z8VACTU
    manufacturer: KEMET
    thesis_line: "1.2.9"
    description: servos 7-8 supply capacitor (one per header pair), 10 V 0603
    at: [16.6, 0.9, 0]
    pins: {"1": VSERVO_B, "2": GND}
  C13:
    symbol: Device:C_Polarized
    footprint: Capacitor_SMD:CP_Elec_6.3x7.7
    value: 220uF
    mpn: EEE-FK1C221P
    manufacturer: Panasonic
    thesis_line: ""   # not in appendix A
    description: supply A bulk capacitor, 220 uF 16 V low-ESR aluminium electrolytic 6.3 x 7.7 mm
    at: [-3.6, -22.2, 0]
    pins: {"1": VSERVO_A, "2": GND}
  C14:
    symbol: Device:C_Polarized
    footprint: Capacitor_SMD:CP_Elec_6.3x7.7
    value: 220uF
    mpn: EEE-FK1C221P
    manufacturer: Panasonic
    thesis_line: ""   # not in appendix A
    description: supply B bulk capacitor, 220 uF 16 V low-ESR aluminium electrolytic 6.3 x 7.7 mm
    at: [22.2, -3.3, 90]
    pins: {"1": VSERVO_B, "2": GND}
  C15:
    symbol: Device:C
    footprint: Capacitor_SMD:C_0402_1005Metric
    value: 100nF
    mpn: C0402C104K4RACTU
    manufacturer: KEMET
    thesis_line: "1.2.8"
    description: AREF decoupling (pin 20), 16 V X7R 0402
    at: [6.15, 2, 180]
    pins: {"1": GND, "2": AREF}
  R1:
    symbol: Device:R
    footprint: Resistor_SMD:R_0603_1608Metric
    value: 1K
    mpn: RR0816P-102-D
    manufacturer: Susumu
    thesis_line: "1.2.6"
    description: supply A LED resistor, 1/16 W 0603
    at: [6.5, -19.6, 0]
    pins: {"1": LED_PWR_A, "2": VSERVO_A}
  R2:
    symbol: Device:R
    footprint: Resistor_SMD:R_0603_1608Metric
    value: 1K
    mpn: RR0816P-102-D
    manufacturer: Susumu
    thesis_line: "1.2.6"
    description: supply B LED resistor, 1/16 W 0603
    at: [21.5, 4, 0]
    pins: {"1": LED_PWR_B, "2": VSERVO_B}
  R3:
    symbol: Device:R
    footprint: Resistor_SMD:R_0603_1608Metric
    value: 1K
    mpn: RR0816P-102-D
    manufacturer: Susumu
    thesis_line: "1.2.6"
    description: TX LED resistor, 1/16 W 0603
    at: [-9.6, 12.9, 0]
    pins: {"1": +5V, "2": LED_TX}
  R4:
    symbol: Device:R
    footprint: Resistor_SMD:R_0603_1608Metric
    value: 1K
    mpn: RR0816P-102-D
    manufacturer: Susumu
    thesis_line: "1.2.6"
    description: RX LED resistor, 1/16 W 0603
    at: [-9.6, 11.2, 0]
    pins: {"1": +5V, "2": LED_RX}
  R5:
    symbol: Device:R
    footprint: Resistor_SMD:R_0603_1608Metric
    value: 1K
    mpn: RR0816P-102-D
    manufacturer: Susumu
    thesis_line: "1.2.6"
    description: user LED (D13) resistor, 1/16 W 0603
    at: [-7.9, 5, 0]
    pins: {"1": SCK, "2": LED_USER}
  R6:
    symbol: Device:R
    footprint: Resistor_SMD:R_0603_1608Metric
    value: 10K
    mpn: CRCW060310K0FKEA
    manufacturer: Vishay
    thesis_line: "1.2.7"
    description: reset pull-up, 1/10 W 1% 0603
    at: [-2.6, 9.2, 180]
    pins: {"1": +5V, "2": RESET}
  R7:
    symbol: Device:R
    footprint: Resistor_SMD:R_0603_1608Metric
    value: 10K
    mpn: CRCW060310K0FKEA
    manufacturer: Vishay
    thesis_line: "1.2.7"
    description: I2C SDA pull-up, 1/10 W 1% 0603
    at: [1.3, 9.2, 90]
    pins: {"1": SDA, "2": +5V}
  R8:
    symbol: Device:R
    footprint: Resistor_SMD:R_0603_1608Metric
    value: 10K
    mpn: CRCW060310K0FKEA
    manufacturer: Vishay
    thesis_line: "1.2.7"
    description: I2C SCL pull-up, 1/10 W 1% 0603
    at: [-0.25, 9.2, 90]
    pins: {"1": SCL, "2": +5V}
  R9:
    symbol: Device:R
    footprint: Resistor_SMD:R_0603_1608Metric
    value: 1K
    mpn: RR0816P-102-D
    manufacturer: Susumu
    thesis_line: "1.2.6"
    description: Bluetooth TX into RXD series resistor, so the FTDI adapter wins when both drive RXD; 1/16 W 0603
    at: [0.2, 12.6, 90]
    pins: {"1": RXD, "2": BT_TX}
  R10:
    symbol: Device:R
    footprint: Resistor_SMD:R_0603_1608Metric
    value: 270R
    mpn: CRCW0603270RFKEA
    manufacturer: Vishay
    thesis_line: ""   # not in appendix A
    description: servo 1 signal series resistor (limits the current into a shorted or unpowered servo), 1/10 W 1% 0603
    at: [-7.4, -6.65, 90]
    pins: {"1": SERVO1_HDR, "2": SERVO1}
  R11:
    symbol: Device:R
    footprint: Resistor_SMD:R_0603_1608Metric
    value: 270R
    mpn: CRCW0603270RFKEA
    manufacturer: Vishay
    thesis_line: ""   # not in appendix A
    description: servo 2 signal series resistor (limits the current into a shorted or unpowered servo), 1/10 W 1% 0603
    at: [-4.3, -6.2, 90]
    pins: {"1": SERVO2_HDR, "2": SERVO2}
  R12:
    symbol: Device:R
    footprint: Resistor_SMD:R_0603_1608Metric
    value: 270R
    mpn: CRCW0603270RFKEA
    manufacturer: Vishay
    thesis_line: ""   # not in appendix A
    description: servo 3 signal series resistor (limits the current into a shorted or unpowered servo), 1/10 W 1% 0603
    at: [3.5, -6.2, 90]
    pins: {"1": SERVO3_HDR, "2": SERVO3}
  R13:
    symbol: Device:R
    footprint: Resistor_SMD:R_0603_1608Metric
    value: 270R
    mpn: CRCW0603270RFKEA
    manufacturer: Vishay
    thesis_line: ""   # not in appendix A
    description: servo 4 signal series resistor (limits the current into a shorted or unpowered servo), 1/10 W 1% 0603
    at: [7.9, -5.85, 90]
    pins: {"1": SERVO4_HDR, "2": SERVO4}
  R14:
    symbol: Device:R
    footprint: Resistor_SMD:R_0603_1608Metric
    value: 270R
    mpn: CRCW0603270RFKEA
    manufacturer: Vishay
    thesis_line: ""   # not in appendix A
    description: servo 5 signal series resistor (limits the current into a shorted or unpowered servo), 1/10 W 1% 0603
    at: [8.2, -8.2, 0]
    pins: {"1": SERVO5, "2": SERVO5_HDR}
  R15:
    symbol: Device:R
    footprint: Resistor_SMD:R_0603_1608Metric
    value: 270R
    mpn: CRCW0603270RFKEA
    manufacturer: Vishay
    thesis_line: ""   # not in appendix A
    description: servo 6 signal series resistor (limits the current into a shorted or unpowered servo), 1/10 W 1% 0603
    at: [8.2, -3.2, 0]
    pins: {"1": SERVO6, "2": SERVO6_HDR}
  R16:
    symbol: Device:R
    footprint: Resistor_SMD:R_0603_1608Metric
    value: 270R
    mpn: CRCW0603270RFKEA
    manufacturer: Vishay
    thesis_line: ""   # not in appendix A
    description: servo 7 signal series resistor (limits the current into a shorted or unpowered servo), 1/10 W 1% 0603
    at: [8.2, 3.6, 0]
    pins: {"1": SERVO7, "2": SERVO7_HDR}
  R17:
    symbol: Device:R
    footprint: Resistor_SMD:R_0603_1608Metric
    value: 270R
    mpn: CRCW0603270RFKEA
    manufacturer: Vishay
    thesis_line: ""   # not in appendix A
    description: servo 8 signal series resistor (limits the current into a shorted or unpowered servo), 1/10 W 1% 0603
    at: [8.2, 7.6, 0]
    pins: {"1": SERVO8, "2": SERVO8_HDR}
  D1:
    symbol: Device:LED
    footprint: LED_SMD:LED_0603_1608Metric
    value: red
    mpn: VLMS1300-GS08
    manufacturer: Vishay
    thesis_line: "1.2.2"
    description: supply A power LED, super red 0603
    at: [6.5, -21.6, 180]
    pins: {"1": GND, "2": LED_PWR_A}
  D2:
    symbol: Device:LED
    footprint: LED_SMD:LED_0603_1608Metric
    value: red
    mpn: VLMS1300-GS08
    manufacturer: Vishay
    thesis_line: "1.2.2"
    description: supply B power LED, super red 0603
    at: [21.5, 6, 180]
    pins: {"1": GND, "2": LED_PWR_B}
  D3:
    symbol: Device:LED
    footprint: LED_SMD:LED_0603_1608Metric
    value: blue
    mpn: LTST-C193TBKT-5A
    manufacturer: Lite-On
    thesis_line: "1.2.3"
    description: serial TX LED (lights while the line is low), blue 0603
    at: [-6.6, 12.9, 180]
    pins: {"1": TXD, "2": LED_TX}
  D4:
    symbol: Device:LED
    footprint: LED_SMD:LED_0603_1608Metric
    value: blue
    mpn: LTST-C193TBKT-5A
    manufacturer: Lite-On
    thesis_line: "1.2.3"
    description: serial RX LED (lights while the line is low), blue 0603
    at: [-6.6, 11.2, 180]
    pins: {"1": RXD, "2": LED_RX}
  D5:
    symbol: Device:LED
    footprint: LED_SMD:LED_0603_1608Metric
    value: green
    mpn: LG Q971-KN-1
    manufacturer: ams OSRAM
    thesis_line: "1.2.4"
    description: user LED on D13, green 0603
    at: [-7.9, 6.7, 0]
    pins: {"1": GND, "2": LED_USER}
  F1:
    symbol: Device:Fuse
    footprint: Fuse:Fuse_1206_3216Metric
    value: 5A
    mpn: 0466005.NRHF
    manufacturer: Littelfuse
    thesis_line: ""   # not in appendix A
    description: supply A fuse, 5 A fast-acting 1206 (design current 4 A, four stalled servos)
    at: [-15.2, -22.6, 0]
    pins: {"1": VA_IN, "2": VA_FUSED}
  F2:
    symbol: Device:Fuse
    footprint: Fuse:Fuse_1206_3216Metric
    value: 5A
    mpn: 0466005.NRHF
    manufacturer: Littelfuse
    thesis_line: ""   # not in appendix A
    description: supply B fuse, 5 A fast-acting 1206 (design current 4 A, four stalled servos)
    at: [22.6, -15, 90]
    pins: {"1": VB_IN, "2": VB_FUSED}
  Q1:
    symbol: Transistor_FET:DMP3013SFV
    footprint: Package_SON:Diodes_PowerDI3333-8
    value: DMP3013SFV
    mpn: DMP3013SFV-7
    manufacturer: Diodes Inc.
    thesis_line: ""   # not in appendix A
    description: supply A reverse-polarity protection, P-MOSFET -30 V 9.5 mOhm (gate to GND, off when the battery is reversed)
    at: [-10.8, -22.6, 180]
    pins: {"1": VSERVO_A, "2": VSERVO_A, "3": VSERVO_A, "4": GND, "5": VA_FUSED}
  Q2:
    symbol: Transistor_FET:DMP3013SFV
    footprint: Package_SON:Diodes_PowerDI3333-8
    value: DMP3013SFV
    mpn: DMP3013SFV-7
    manufacturer: Diodes Inc.
    thesis_line: ""   # not in appendix A
    description: supply B reverse-polarity protection, P-MOSFET -30 V 9.5 mOhm (gate to GND, off when the battery is reversed)
    at: [22.6, -10.4, 270]
    pins: {"1": VSERVO_B, "2": VSERVO_B, "3": VSERVO_B, "4": GND, "5": VB_FUSED}
  SW1:
    symbol: Switch:SW_Push
    footprint: Button_Switch_SMD:SW_SPST_FSMSM
    value: tactile 6x3.5mm
    mpn: FSMSM
    manufacturer: TE Connectivity
    thesis_line: "1.2.13"
    description: reset push button, 6 x 3.5 mm SMD tactile switch
    at: [-5, 16.2, 0]
    pins: {"1": RESET, "2": GND}
  SW2:
    symbol: Switch:SW_Push
    footprint: Button_Switch_SMD:SW_SPST_FSMSM
    value: tactile 6x3.5mm
    mpn: FSMSM
    manufacturer: TE Connectivity
    thesis_line: "1.2.13"
    description: user push button on D2, 6 x 3.5 mm SMD tactile switch
    at: [-22.8, 3.3, 90]
    pins: {"1": BUTTON, "2": GND}
  SW3:
    symbol: Switch:SW_SPDT
    footprint: Button_Switch_THT:SW_Slide_SPDT_Straight_CK_OS102011MS2Q
    value: SPDT slide
    mpn: OS102011MS2QN1
    manufacturer: C&K
    thesis_line: "1.2.16"
    description: logic power slide switch (connector A to the regulator); replaces the thesis' EOZ 1K2, same 2.54 mm class
    at: [-22.8, -10.6, 90]
    pins: {"1": NC, "2": VSERVO_A, "3": VIN}
  J1:
    symbol: Connector_Generic:Conn_01x02
    footprint: Connector_Molex:Molex_KK-254_AE-6410-02A_1x02_P2.54mm_Vertical
    value: KK254 1x02
    mpn: 22-27-2021
    manufacturer: Molex
    thesis_line: "1.2.15"
    description: supply A input (logic regulator + servos 1-4), 4.8-6.0 V, polarised 2-pin KK 254
    at: [-19.5, -22.2, 180]
    pins: {"1": VA_IN, "2": GND}
    labels: {side: above, names: ["+", "-"]}
  J2:
    symbol: Connector_Generic:Conn_01x02
    footprint: Connector_Molex:Molex_KK-254_AE-6410-02A_1x02_P2.54mm_Vertical
    value: KK254 1x02
    mpn: 22-27-2021
    manufacturer: Molex
    thesis_line: "1.2.15"
    description: supply B input (servos 5-8), 4.8-6.0 V, polarised 2-pin KK 254
    at: [22.1, -19.2, 270]
    pins: {"1": VB_IN, "2": GND}
    labels: {side: left, names: ["+", "-"]}
  J3:
    symbol: Connector_Generic:Conn_01x03
    footprint: Connector_PinHeader_2.54mm:PinHeader_1x03_P2.54mm_Vertical
    value: 1x03 header
    mpn: 68004-236HLF
    manufacturer: Amphenol FCI
    thesis_line: "1.2.18"
    description: servo 1 header (signal D8, +V A, GND), 3 pins cut from a 36-pin strip
    at: [-9, -11, 0]
    pins: {"1": SERVO1_HDR, "2": VSERVO_A, "3": GND}
    labels: {side: left, names: [S, "+", "-"]}
  J4:
    symbol: Connector_Generic:Conn_01x03
    footprint: Connector_PinHeader_2.54mm:PinHeader_1x03_P2.54mm_Vertical
    value: 1x03 header
    mpn: 68004-236HLF
    manufacturer: Amphenol FCI
    thesis_line: "1.2.18"
    description: servo 2 header (signal D9, +V A, GND), 3 pins cut from a 36-pin strip
    at: [-4.3, -11, 0]
    pins: {"1": SERVO2_HDR, "2": VSERVO_A, "3": GND}
    labels: {side: left, names: [S, "+", "-"]}
  J5:
    symbol: Connector_Generic:Conn_01x03
    footprint: Connector_PinHeader_2.54mm:PinHeader_1x03_P2.54mm_Vertical
    value: 1x03 header
    mpn: 68004-236HLF
    manufacturer: Amphenol FCI
    thesis_line: "1.2.18"
    description: servo 3 header (signal D10, +V A, GND), 3 pins cut from a 36-pin strip
    at: [3.5, -11, 0]
    pins: {"1": SERVO3_HDR, "2": VSERVO_A, "3": GND}
    labels: {side: left, names: [S, "+", "-"]}
  J6:
    symbol: Connector_Generic:Conn_01x03
    footprint: Connector_PinHeader_2.54mm:PinHeader_1x03_P2.54mm_Vertical
    value: 1x03 header
    mpn: 68004-236HLF
    manufacturer: Amphenol FCI
    thesis_line: "1.2.18"
    description: servo 4 header (signal D11, +V A, GND), 3 pins cut from a 36-pin strip
    at: [7.9, -11, 0]
    pins: {"1": SERVO4_HDR, "2": VSERVO_A, "3": GND}
    labels: {side: left, names: [S, "+", "-"]}
  J7:
    symbol: Connector_Generic:Conn_01x03
    footprint: Connector_PinHeader_2.54mm:PinHeader_1x03_P2.54mm_Vertical
    value: 1x03 header
    mpn: 68004-236HLF
    manufacturer: Amphenol FCI
    thesis_line: "1.2.18"
    description: servo 5 header (signal A0, +V B, GND), 3 pins cut from a 36-pin strip
    at: [11.6, -8.2, 90]
    pins: {"1": SERVO5_HDR, "2": VSERVO_B, "3": GND}
    labels: {side: above, names: [S, "+", "-"]}
  J8:
    symbol: Connector_Generic:Conn_01x03
    footprint: Connector_PinHeader_2.54mm:PinHeader_1x03_P2.54mm_Vertical
    value: 1x03 header
    mpn: 68004-236HLF
    manufacturer: Amphenol FCI
    thesis_line: "1.2.18"
    description: servo 6 header (signal A1, +V B, GND), 3 pins cut from a 36-pin strip
    at: [11.6, -3.2, 90]
    pins: {"1": SERVO6_HDR, "2": VSERVO_B, "3": GND}
    labels: {side: above, names: [S, "+", "-"]}
  J9:
    symbol: Connector_Generic:Conn_01x03
    footprint: Connector_PinHeader_2.54mm:PinHeader_1x03_P2.54mm_Vertical
    value: 1x03 header
    mpn: 68004-236HLF
    manufacturer: Amphenol FCI
    thesis_line: "1.2.18"
    description: servo 7 header (signal A2, +V B, GND), 3 pins cut from a 36-pin strip
    at: [11.6, 3.6, 90]
    pins: {"1": SERVO7_HDR, "2": VSERVO_B, "3": GND}
    labels: {side: above, names: [S, "+", "-"]}
  J10:
    symbol: Connector_Generic:Conn_01x03
    footprint: Connector_PinHeader_2.54mm:PinHeader_1x03_P2.54mm_Vertical
    value: 1x03 header
    mpn: 68004-236HLF
    manufacturer: Amphenol FCI
    thesis_line: "1.2.18"
    description: servo 8 header (signal A3, +V B, GND), 3 pins cut from a 36-pin strip
    at: [11.6, 8.6, 90]
    pins: {"1": SERVO8_HDR, "2": VSERVO_B, "3": GND}
    labels: {side: above, names: [S, "+", "-"]}
  J11:
    symbol: Connector_Generic:Conn_01x06
    footprint: Connector_PinHeader_2.54mm:PinHeader_1x06_P2.54mm_Vertical
    value: 1x06 header
    mpn: 68004-236HLF
    manufacturer: Amphenol FCI
    thesis_line: "1.2.18"
    description: FTDI-cable serial header (GND CTS VCC TXD RXD DTR), 6 pins cut from a 36-pin strip
    at: [-10, 23.2, 270]
    pins: {"1": GND, "2": GND, "3": +5V, "4": RXD, "5": TXD, "6": DTR}
    labels: {side: below, names: [GND, CTS, 5V, RXI, TXO, DTR]}
  J12:
    symbol: Connector_Generic:Conn_02x03_Odd_Even
    footprint: Connector_PinHeader_2.54mm:PinHeader_2x03_P2.54mm_Vertical
    value: 2x03 header
    mpn: TSW-103-07-G-D
    manufacturer: Samtec
    thesis_line: "1.2.17"
    description: AVR ISP header (MISO VCC SCK MOSI RESET GND); replaces the thesis' 6-pin shrouded header
    at: [3, 12.8, 90]
    pins: {"1": MISO, "2": +5V, "3": SCK, "4": SERVO4, "5": RESET, "6": GND}
    labels: {side: below+above, names: [MI, 5V, SCK, MO, RST, GND]}
  J13:
    symbol: Connector_Generic:Conn_01x04
    footprint: Connector_PinHeader_2.54mm:PinHeader_1x04_P2.54mm_Vertical
    value: 1x04 header
    mpn: 68004-236HLF
    manufacturer: Amphenol FCI
    thesis_line: "1.2.18"
    description: I2C header to the second board (GND +5V SDA SCL), 4 pins cut from a 36-pin strip
    at: [10, 23.2, 90]
    pins: {"1": GND, "2": +5V, "3": SDA, "4": SCL}
    labels: {side: below, names: [GND, 5V, SDA, SCL]}
  J14:
    symbol: Connector_Generic:Conn_01x06
    footprint: Connector_PinHeader_2.54mm:PinHeader_1x06_P2.54mm_Vertical
    value: 1x06 header
    mpn: 68004-236HLF
    manufacturer: Amphenol FCI
    thesis_line: "1.2.18"
    description: Bluetooth module header in the HC-05/HC-06 carrier order (STATE RXD TXD GND VCC EN; a 4-pin JY-MCU fits the middle four), 6 pins cut from a 36-pin strip
    at: [6.35, 23.2, 270]
    pins: {"1": NC, "2": TXD, "3": BT_TX, "4": GND, "5": +5V, "6": NC}
    labels: {side: below, names: [ST, RX, TX, GND, VCC, EN]}
