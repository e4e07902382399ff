# hormodular parts catalog: every purchasable item of the thesis' appendix A
# (Cost Estimation, thesis dated 2014-06-22), plus PLA filament and the TowerPro SG90.
#
# Money is written as quoted decimal strings ("1.395") so that YAML never turns a
# price into a binary float. Every price carries its currency and the date it was
# valid; `estimate: true` marks a price that is NOT a quote from the thesis or a
# supplier but an estimate of a typical public price (see docs/bom.md, "Updating prices").
#
# `prices` is a list of quantity price breaks: the unit price applies when the whole
# order needs at least `min_quantity` of the item. The first break must be at 1.
# `thesis_price` is the unit price exactly as appendix A extends it (used by
# `--pricing thesis`); `thesis_code` is the appendix A line.

currency: EUR

filament:
  id: pla-filament
  name: PLA filament, 1.75 mm, 1 kg spool
  material: PLA
  density_g_cm3: "1.24"        # typical PLA (NatureWorks Ingeo 4043D datasheet value)
  price_per_kg: "20.00"
  currency: EUR
  price_date: "2025-01-01"
  estimate: true
  source: estimate of a typical EU retail price for 1 kg PLA spools (18-25 EUR), not a quote

items:
  # --- module (appendix A 1.1) -------------------------------------------------
  repy-upper-printed:
    name: REPY-2 upper part, 3D printed in PLA
    thesis_code: "1.1.1"
    supplier: self-printed
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.1.1 (flat price, includes manufacturing and preparation)
    thesis_price: "1.50"
    prices: [{min_quantity: 1, unit_price: "1.50"}]
  repy-lower-printed:
    name: REPY-2 lower part, 3D printed in PLA
    thesis_code: "1.1.2"
    supplier: self-printed
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.1.2 (flat price, includes manufacturing and preparation)
    thesis_price: "1.50"
    prices: [{min_quantity: 1, unit_price: "1.50"}]
  futaba-s3003:
    name: Servo Futaba S3003
    thesis_code: "1.1.3"
    servo: futaba3003s
    manufacturer: Futaba
    mpn: S3003
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.1.3
    thesis_price: "9.00"
    prices:
      - {min_quantity: 1, unit_price: "9.00"}
      - {min_quantity: 10, unit_price: "8.50", estimate: true,
         source: "estimated 10+ hobby-shop multi-buy discount (about 5 %), not a quote"}
  towerpro-sg90:
    name: Servo TowerPro SG90
    servo: towerpro-sg90
    manufacturer: TowerPro
    mpn: SG90
    currency: EUR
    price_date: "2025-01-01"
    estimate: true
    source: estimate of typical EU hobby-shop single-unit prices (2-3 EUR), not a quote
    prices:
      - {min_quantity: 1, unit_price: "2.50"}
      - {min_quantity: 10, unit_price: "1.80", estimate: true,
         source: "estimated from typical 10-packs (about 18 EUR), not a quote"}
  m3x8-screw:
    name: M3x8 mm screw
    thesis_code: "1.1.4"
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.1.4
    thesis_price: "0.02"
    prices:
      - {min_quantity: 1, unit_price: "0.02"}
      - {min_quantity: 100, unit_price: "0.012", estimate: true,
         source: "estimated bag-of-100 price, not a quote"}
  m3x10-screw:
    name: M3x10 mm screw
    thesis_code: "1.1.5"
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.1.5
    thesis_price: "0.02"
    prices:
      - {min_quantity: 1, unit_price: "0.02"}
      - {min_quantity: 100, unit_price: "0.012", estimate: true,
         source: "estimated bag-of-100 price, not a quote"}
  m3-nut:
    name: M3 nut
    thesis_code: "1.1.6, 1.3.6"
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.1.6 and 1.3.6
    thesis_price: "0.03"
    prices:
      - {min_quantity: 1, unit_price: "0.03"}
      - {min_quantity: 100, unit_price: "0.015", estimate: true,
         source: "estimated bag-of-100 price, not a quote"}
  m3-washer:
    name: M3 washer
    thesis_code: "1.1.7"
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.1.7
    thesis_price: "0.02"
    prices:
      - {min_quantity: 1, unit_price: "0.02"}
      - {min_quantity: 100, unit_price: "0.01", estimate: true,
         source: "estimated bag-of-100 price, not a quote"}

  # --- standard fasteners the CAD chooses from (hormodular.cad fastener table) ---
  # id: <kind>-<size>x<length>, lower case; prices are estimates for bags of 100
  # (0.015-0.04 EUR a piece plus 0.1 cent per mm), not quotes.
  iso7380-m3x4: {name: "ISO 7380 button head screw M3x4", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.044"}]}
  iso7380-m3x5: {name: "ISO 7380 button head screw M3x5", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.045"}]}
  iso7380-m3x6: {name: "ISO 7380 button head screw M3x6", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.046"}]}
  iso7380-m3x8: {name: "ISO 7380 button head screw M3x8", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.048"}]}
  iso7380-m3x10: {name: "ISO 7380 button head screw M3x10", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.050"}]}
  iso7380-m3x12: {name: "ISO 7380 button head screw M3x12", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.052"}]}
  iso7380-m3x16: {name: "ISO 7380 button head screw M3x16", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.056"}]}
  iso7380-m3x20: {name: "ISO 7380 button head screw M3x20", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.060"}]}
  iso7380-m3x25: {name: "ISO 7380 button head screw M3x25", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.065"}]}
  iso7380-m3x30: {name: "ISO 7380 button head screw M3x30", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.070"}]}
  iso4762-m2x3: {name: "ISO 4762 socket head cap screw M2x3", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.033"}]}
  iso4762-m2x4: {name: "ISO 4762 socket head cap screw M2x4", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.034"}]}
  iso4762-m2x5: {name: "ISO 4762 socket head cap screw M2x5", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.035"}]}
  iso4762-m2x6: {name: "ISO 4762 socket head cap screw M2x6", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.036"}]}
  iso4762-m2x8: {name: "ISO 4762 socket head cap screw M2x8", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.038"}]}
  iso4762-m2x10: {name: "ISO 4762 socket head cap screw M2x10", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.040"}]}
  iso4762-m2x12: {name: "ISO 4762 socket head cap screw M2x12", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.042"}]}
  iso4762-m2x16: {name: "ISO 4762 socket head cap screw M2x16", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.046"}]}
  iso4762-m2x20: {name: "ISO 4762 socket head cap screw M2x20", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.050"}]}
  iso4762-m2.5x4: {name: "ISO 4762 socket head cap screw M2.5x4", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.034"}]}
  iso4762-m2.5x5: {name: "ISO 4762 socket head cap screw M2.5x5", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.035"}]}
  iso4762-m2.5x6: {name: "ISO 4762 socket head cap screw M2.5x6", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.036"}]}
  iso4762-m2.5x8: {name: "ISO 4762 socket head cap screw M2.5x8", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.038"}]}
  iso4762-m2.5x10: {name: "ISO 4762 socket head cap screw M2.5x10", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.040"}]}
  iso4762-m2.5x12: {name: "ISO 4762 socket head cap screw M2.5x12", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.042"}]}
  iso4762-m2.5x16: {name: "ISO 4762 socket head cap screw M2.5x16", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.046"}]}
  iso4762-m2.5x20: {name: "ISO 4762 socket head cap screw M2.5x20", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.050"}]}
  iso4762-m2.5x25: {name: "ISO 4762 socket head cap screw M2.5x25", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.055"}]}
  iso4762-m3x4: {name: "ISO 4762 socket head cap screw M3x4", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.034"}]}
  iso4762-m3x5: {name: "ISO 4762 socket head cap screw M3x5", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.035"}]}
  iso4762-m3x6: {name: "ISO 4762 socket head cap screw M3x6", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.036"}]}
  iso4762-m3x8: {name: "ISO 4762 socket head cap screw M3x8", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.038"}]}
  iso4762-m3x10: {name: "ISO 4762 socket head cap screw M3x10", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.040"}]}
  iso4762-m3x12: {name: "ISO 4762 socket head cap screw M3x12", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.042"}]}
  iso4762-m3x14: {name: "ISO 4762 socket head cap screw M3x14", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.044"}]}
  iso4762-m3x16: {name: "ISO 4762 socket head cap screw M3x16", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.046"}]}
  iso4762-m3x20: {name: "ISO 4762 socket head cap screw M3x20", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.050"}]}
  iso4762-m3x25: {name: "ISO 4762 socket head cap screw M3x25", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.055"}]}
  iso4762-m3x30: {name: "ISO 4762 socket head cap screw M3x30", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.060"}]}
  iso7045-m2x3: {name: "ISO 7045 pan head screw M2x3", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.023"}]}
  iso7045-m2x4: {name: "ISO 7045 pan head screw M2x4", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.024"}]}
  iso7045-m2x5: {name: "ISO 7045 pan head screw M2x5", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.025"}]}
  iso7045-m2x6: {name: "ISO 7045 pan head screw M2x6", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.026"}]}
  iso7045-m2x8: {name: "ISO 7045 pan head screw M2x8", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.028"}]}
  iso7045-m2x10: {name: "ISO 7045 pan head screw M2x10", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.030"}]}
  iso7045-m2x12: {name: "ISO 7045 pan head screw M2x12", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.032"}]}
  iso7045-m2x16: {name: "ISO 7045 pan head screw M2x16", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.036"}]}
  iso7045-m2x20: {name: "ISO 7045 pan head screw M2x20", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.040"}]}
  iso7045-m2.5x3: {name: "ISO 7045 pan head screw M2.5x3", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.023"}]}
  iso7045-m2.5x4: {name: "ISO 7045 pan head screw M2.5x4", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.024"}]}
  iso7045-m2.5x5: {name: "ISO 7045 pan head screw M2.5x5", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.025"}]}
  iso7045-m2.5x6: {name: "ISO 7045 pan head screw M2.5x6", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.026"}]}
  iso7045-m2.5x8: {name: "ISO 7045 pan head screw M2.5x8", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.028"}]}
  iso7045-m2.5x10: {name: "ISO 7045 pan head screw M2.5x10", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.030"}]}
  iso7045-m2.5x12: {name: "ISO 7045 pan head screw M2.5x12", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.032"}]}
  iso7045-m2.5x16: {name: "ISO 7045 pan head screw M2.5x16", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.036"}]}
  iso7045-m2.5x20: {name: "ISO 7045 pan head screw M2.5x20", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.040"}]}
  iso7045-m2.5x25: {name: "ISO 7045 pan head screw M2.5x25", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.045"}]}
  iso7045-m3x4: {name: "ISO 7045 pan head screw M3x4", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.024"}]}
  iso7045-m3x5: {name: "ISO 7045 pan head screw M3x5", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.025"}]}
  iso7045-m3x6: {name: "ISO 7045 pan head screw M3x6", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.026"}]}
  iso7045-m3x8: {name: "ISO 7045 pan head screw M3x8", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.028"}]}
  iso7045-m3x10: {name: "ISO 7045 pan head screw M3x10", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.030"}]}
  iso7045-m3x12: {name: "ISO 7045 pan head screw M3x12", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.032"}]}
  iso7045-m3x16: {name: "ISO 7045 pan head screw M3x16", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.036"}]}
  iso7045-m3x20: {name: "ISO 7045 pan head screw M3x20", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.040"}]}
  iso7045-m3x25: {name: "ISO 7045 pan head screw M3x25", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.045"}]}
  iso7045-m3x30: {name: "ISO 7045 pan head screw M3x30", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.050"}]}
  iso7049-st2.2x4.5: {name: "ISO 7049 self-tapping pan head screw ST2.2x4.5", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.019"}]}
  iso7049-st2.2x6.5: {name: "ISO 7049 self-tapping pan head screw ST2.2x6.5", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.021"}]}
  iso7049-st2.2x9.5: {name: "ISO 7049 self-tapping pan head screw ST2.2x9.5", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.025"}]}
  iso7049-st2.2x13: {name: "ISO 7049 self-tapping pan head screw ST2.2x13", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.028"}]}
  iso7049-st2.2x16: {name: "ISO 7049 self-tapping pan head screw ST2.2x16", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.031"}]}
  iso7049-st2.9x6.5: {name: "ISO 7049 self-tapping pan head screw ST2.9x6.5", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.021"}]}
  iso7049-st2.9x9.5: {name: "ISO 7049 self-tapping pan head screw ST2.9x9.5", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.025"}]}
  iso7049-st2.9x13: {name: "ISO 7049 self-tapping pan head screw ST2.9x13", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.028"}]}
  iso7049-st2.9x16: {name: "ISO 7049 self-tapping pan head screw ST2.9x16", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.031"}]}
  iso7049-st2.9x19: {name: "ISO 7049 self-tapping pan head screw ST2.9x19", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.034"}]}
  iso7049-st2.9x22: {name: "ISO 7049 self-tapping pan head screw ST2.9x22", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.037"}]}
  iso7049-st2.9x25: {name: "ISO 7049 self-tapping pan head screw ST2.9x25", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.040"}]}
  iso4032-m2: {name: "ISO 4032 hexagon nut M2", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.015"}]}
  iso4032-m2.5: {name: "ISO 4032 hexagon nut M2.5", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.015"}]}
  iso7089-m2: {name: "ISO 7089 washer M2", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.010"}]}
  iso7089-m2.5: {name: "ISO 7089 washer M2.5", currency: EUR, price_date: "2026-12-22", estimate: true, source: "estimate of a typical bag-of-100 price, not a quote", prices: [{min_quantity: 1, unit_price: "0.010"}]}

  # --- control board SkymegaSMD (appendix A 1.2) --------------------------------
  skymega-pcb:
    name: SkymegaSMD PCB, 2 layers, 52 x 52 mm
    thesis_code: "1.2.1"
    supplier: Seeed Studio (Fusion PCB)
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.2.1 (1.395 = one tenth of a 10-board prototype order)
    thesis_price: "1.395"
    prices: [{min_quantity: 1, unit_price: "1.395"}]
  led-red-0603:
    name: LED red 0603
    thesis_code: "1.2.2"
    manufacturer: Vishay
    mpn: VLMS1300-GS08
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.2.2
    thesis_price: "0.064"
    prices: [{min_quantity: 1, unit_price: "0.064"}]
  led-blue-0603:
    name: LED blue 470 nm 0603
    thesis_code: "1.2.3"
    manufacturer: Lite-On
    mpn: LTST-C193TBKT-5A
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.2.3
    thesis_price: "0.08"
    prices: [{min_quantity: 1, unit_price: "0.08"}]
  led-green-0603:
    name: LED green 570 nm 0603
    thesis_code: "1.2.4"
    manufacturer: OSRAM
    mpn: LG Q971-KN-1
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.2.4
    thesis_price: "0.04"
    prices: [{min_quantity: 1, unit_price: "0.04"}]
  atmega328p-au:
    name: ATmega328P-AU microcontroller, 32 KB flash, TQFP-32
    thesis_code: "1.2.5"
    manufacturer: Atmel (Microchip)
    mpn: ATMEGA328P-AU
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.2.5
    thesis_price: "2.50"
    prices:
      - {min_quantity: 1, unit_price: "2.50"}
      - {min_quantity: 25, unit_price: "2.30", estimate: true,
         source: "estimated distributor 25+ break (about 8 % off), not a quote"}
      - {min_quantity: 100, unit_price: "2.10", estimate: true,
         source: "estimated distributor 100+ break (about 16 % off), not a quote"}
  resistor-1k-0603:
    name: Resistor 1 kOhm 1/16 W 0.5 % 0603
    thesis_code: "1.2.6"
    manufacturer: Susumu
    mpn: RR0816P-102-D
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.2.6
    thesis_price: "0.064"
    prices: [{min_quantity: 1, unit_price: "0.064"}]
  resistor-10k-0603:
    name: Resistor 10 kOhm 1/10 W 1 % 0603
    thesis_code: "1.2.7"
    manufacturer: Vishay Dale
    mpn: CRCW060310K0FKEA
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.2.7
    thesis_price: "0.016"
    prices: [{min_quantity: 1, unit_price: "0.016"}]
  capacitor-100n-0603:
    name: Ceramic capacitor 0.1 uF 25 V 0603
    thesis_code: "1.2.8"
    manufacturer: KEMET
    mpn: C0603C104K3RACTU
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.2.8
    thesis_price: "0.016"
    prices: [{min_quantity: 1, unit_price: "0.016"}]
  capacitor-1u-0603:
    name: Ceramic capacitor 1 uF 10 V 0603
    thesis_code: "1.2.9"
    manufacturer: KEMET
    mpn: C0603C105Z8VACTU
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.2.9
    thesis_price: "0.024"
    prices: [{min_quantity: 1, unit_price: "0.024"}]
  capacitor-27p-0603:
    name: Ceramic capacitor 27 pF 50 V 0603
    thesis_code: "1.2.10"
    manufacturer: KEMET
    mpn: C0603C270J5GACTU
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.2.10
    thesis_price: "0.016"
    prices: [{min_quantity: 1, unit_price: "0.016"}]
  tantalum-10u-1206:
    name: Tantalum capacitor 10 uF 10 V 1206
    thesis_code: "1.2.11"
    manufacturer: Nichicon
    mpn: F931A106MAA
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.2.11
    thesis_price: "0.112"
    prices: [{min_quantity: 1, unit_price: "0.112"}]
  crystal-16mhz:
    name: Crystal 16.000 MHz 30 ppm SMD
    thesis_code: "1.2.12"
    manufacturer: TXC
    mpn: 7A-16.000MAAJ-T
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.2.12
    thesis_price: "0.752"
    prices: [{min_quantity: 1, unit_price: "0.752"}]
  tact-switch-smd:
    name: Tactile switch 3.5 x 6 mm SMD
    thesis_code: "1.2.13"
    manufacturer: TE Connectivity (Alcoswitch)
    mpn: FSMSM
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.2.13
    thesis_price: "0.231"
    prices: [{min_quantity: 1, unit_price: "0.231"}]
  ldo-mic5205-5v:
    name: MIC5205 5 V LDO regulator, SOT-23-5
    thesis_code: "1.2.14"
    manufacturer: Micrel (Microchip)
    mpn: MIC5205-5.0YM5 TR
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.2.14
    thesis_price: "0.50"
    prices: [{min_quantity: 1, unit_price: "0.50"}]
  molex-power-2pin:
    name: 2-pin polarised power connector
    thesis_code: "1.2.15"
    manufacturer: Molex
    mpn: 22-27-2021
    currency: EUR
    price_date: "2014-06-22"
    # Appendix A prints unit price 0.235 but extends 2 units to 0.87; the board
    # subtotal 13.54 only adds up with 0.87, so thesis pricing uses 0.87 / 2.
    source: thesis appendix A 1.2.15 (unit price 0.235; its line total 0.87 is inconsistent)
    thesis_price: "0.435"
    prices: [{min_quantity: 1, unit_price: "0.235"}]
  power-switch-2pos:
    name: 2-position switch, right angle, 2.54 mm
    thesis_code: "1.2.16"
    manufacturer: EOZ
    mpn: 1K2 09.10201.02
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.2.16
    thesis_price: "1.492"
    prices: [{min_quantity: 1, unit_price: "1.492"}]
  servo-header-2x4:
    name: 2x4 right-angle shrouded header, 2.54 mm
    thesis_code: "1.2.17"
    mpn: SEK-18 SV ML LP ANG29 06P PL2
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.2.17 (manufacturer not named)
    thesis_price: "1.08"
    prices: [{min_quantity: 1, unit_price: "1.08"}]
  pin-strip-36-straight:
    name: 36-pin male straight strip, 2.54 mm
    pins_per_unit: 36            # headers are cut from it
    thesis_code: "1.2.18"
    manufacturer: FCI (Amphenol)
    mpn: 68004-236
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.2.18
    thesis_price: "0.824"
    prices: [{min_quantity: 1, unit_price: "0.824"}]
  pin-strip-36-angled:
    name: 36-pin male right-angle strip, 2.54 mm
    pins_per_unit: 36
    thesis_code: "1.2.19"
    manufacturer: 3M
    mpn: 929835-01-36-RK
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.2.19
    thesis_price: "1.06"
    prices: [{min_quantity: 1, unit_price: "1.06"}]

  # --- parts the generated board adds to appendix A (docs/pcb.md: protection, bulk,
  # decoupling, series resistors). Not in the thesis: estimated 2026 single-unit
  # distributor prices, not quotes.
  fuse-5a-1206:
    name: Fuse 5 A fast-acting 32 V 1206
    manufacturer: Littelfuse
    mpn: 0466005.NRHF
    currency: EUR
    price_date: "2026-12-22"
    estimate: true
    source: estimate of a typical single-unit distributor price (0.25-0.40 EUR), not a quote
    prices: [{min_quantity: 1, unit_price: "0.32"}]
  pmosfet-dmp3013sfv:
    name: P-MOSFET -30 V 9.5 mOhm PowerDI3333-8
    manufacturer: Diodes Inc.
    mpn: DMP3013SFV-7
    currency: EUR
    price_date: "2026-12-22"
    estimate: true
    source: estimate of a typical single-unit distributor price (0.35-0.60 EUR), not a quote
    prices: [{min_quantity: 1, unit_price: "0.45"}]
  capacitor-220u-elec:
    name: Aluminium electrolytic capacitor 220 uF 16 V low-ESR 6.3 x 7.7 mm SMD
    manufacturer: Panasonic
    mpn: EEE-FK1C221P
    currency: EUR
    price_date: "2026-12-22"
    estimate: true
    source: estimate of a typical single-unit distributor price (0.25-0.45 EUR), not a quote
    prices: [{min_quantity: 1, unit_price: "0.35"}]
  capacitor-100n-0402:
    name: Ceramic capacitor 0.1 uF 16 V X7R 0402
    manufacturer: KEMET
    mpn: C0402C104K4RACTU
    currency: EUR
    price_date: "2026-12-22"
    estimate: true
    source: estimate of a typical single-unit distributor price (0.01-0.05 EUR), not a quote
    prices: [{min_quantity: 1, unit_price: "0.03"}]
  tantalum-10u-16v-1206:
    name: Tantalum capacitor 10 uF 16 V 1206 (EIA 3216-18)
    manufacturer: KEMET
    mpn: T491A106K016AT
    currency: EUR
    price_date: "2026-12-22"
    estimate: true
    source: estimate of a typical single-unit distributor price (0.15-0.35 EUR), not a quote
    prices: [{min_quantity: 1, unit_price: "0.25"}]
  resistor-270r-0603:
    name: Resistor 270 Ohm 1/10 W 1 % 0603
    manufacturer: Vishay Dale
    mpn: CRCW0603270RFKEA
    currency: EUR
    price_date: "2026-12-22"
    estimate: true
    source: estimate of a typical single-unit distributor price (0.01-0.05 EUR), not a quote
    prices: [{min_quantity: 1, unit_price: "0.03"}]

  # --- other components, one set per robot (appendix A 1.3) ---------------------
  usb-serial-cable:
    name: USB-to-serial converter cable (FTDI FT232RL, 5 V TTL)
    thesis_code: "1.3.1"
    manufacturer: FTDI
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.3.1
    thesis_price: "14.73"
    prices: [{min_quantity: 1, unit_price: "14.73"}]
  lipo-3s-2200:
    name: ZIPPY Flightmax 2200 mAh 3S1P 20C LiPo battery
    thesis_code: "1.3.2"
    supplier: HobbyKing
    manufacturer: ZIPPY
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.3.2
    thesis_price: "10.63"
    prices: [{min_quantity: 1, unit_price: "10.63"}]
  ubec-8-15a:
    name: TURNIGY 8-15A UBEC, 5 V / 6 V output
    thesis_code: "1.3.3"
    supplier: HobbyKing
    manufacturer: TURNIGY
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.3.3
    thesis_price: "11.22"
    prices: [{min_quantity: 1, unit_price: "11.22"}]
  bluetooth-hc06:
    name: JY-MCU Bluetooth serial module (HC-06)
    thesis_code: "1.3.4"
    manufacturer: JY-MCU
    mpn: HC-06
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.3.4
    thesis_price: "8.66"
    prices: [{min_quantity: 1, unit_price: "8.66"}]
  m3x16-screw:
    name: M3x16 mm screw
    thesis_code: "1.3.5"
    currency: EUR
    price_date: "2014-06-22"
    source: thesis appendix A 1.3.5
    thesis_price: "0.02"
    prices:
      - {min_quantity: 1, unit_price: "0.02"}
      - {min_quantity: 100, unit_price: "0.012", estimate: true,
         source: "estimated bag-of-100 price, not a quote"}

# Parts lists ("kits"). `per` says what one kit is counted per; the BOM tree
# multiplies it by that count from the robot description or the CAD.
kits:
  # Control board SkymegaSMD, appendix A 1.2, exactly as itemised (thesis pricing).
  # Appendix A lists 2 PCBs on the per-board list; the thesis subtotal needs both.
  control-board-thesis:
    per: board
    note: >-
      appendix A 1.2 itemisation as printed: 2 PCBs per board, and the power connector
      line extended to 0.87 (2 x 0.435) although its unit price reads 0.235
    parts:
      - {item: skymega-pcb, quantity: 2}
      - {item: led-red-0603, quantity: 2}
      - {item: led-blue-0603, quantity: 2}
      - {item: led-green-0603, quantity: 1}
      - {item: atmega328p-au, quantity: 1}
      - {item: resistor-1k-0603, quantity: 5}
      - {item: resistor-10k-0603, quantity: 3}
      - {item: capacitor-100n-0603, quantity: 4}
      - {item: capacitor-1u-0603, quantity: 8}
      - {item: capacitor-27p-0603, quantity: 2}
      - {item: tantalum-10u-1206, quantity: 2}
      - {item: crystal-16mhz, quantity: 1}
      - {item: tact-switch-smd, quantity: 2}
      - {item: ldo-mic5205-5v, quantity: 1}
      - {item: molex-power-2pin, quantity: 2}
      - {item: power-switch-2pos, quantity: 1}
      - {item: servo-header-2x4, quantity: 1}
      - {item: pin-strip-36-straight, quantity: 1}
      - {item: pin-strip-36-angled, quantity: 1}
  # Catalog pricing with the KiCad project's BOM: what a board needs beyond its
  # component list (the bare PCB is manufactured, not placed).
  control-board-extras:
    per: board
    parts:
      - {item: skymega-pcb, quantity: 1}
  # Appendix A 1.1.4-1.1.7: the module hardware the thesis counted.
  module-fasteners-thesis:
    per: module
    parts:
      - {item: m3x8-screw, quantity: 1}
      - {item: m3x10-screw, quantity: 4}
      - {item: m3-nut, quantity: 4}
      - {item: m3-washer, quantity: 4}
  # Catalog pricing: what one of the CAD's `screw_count` M3 screws needs.
  module-fasteners:
    per: CAD screw
    parts:
      - {item: m3x10-screw, quantity: 1}
      - {item: m3-nut, quantity: 1}
      - {item: m3-washer, quantity: 1}
  # Appendix A 1.3: one set per robot, as the thesis counted it (40 screws and nuts
  # for the 10 links of its 11-module robot).
  shared-thesis:
    per: robot
    parts:
      - {item: usb-serial-cable, quantity: 1}
      - {item: lipo-3s-2200, quantity: 1}
      - {item: ubec-8-15a, quantity: 1}
      - {item: bluetooth-hc06, quantity: 1}
      - {item: m3x16-screw, quantity: 40}
      - {item: m3-nut, quantity: 40}
  shared:
    per: robot
    parts:
      - {item: usb-serial-cable, quantity: 1}
      - {item: lipo-3s-2200, quantity: 1}
      - {item: ubec-8-15a, quantity: 1}
      - {item: bluetooth-hc06, quantity: 1}
  # Catalog pricing: two connectors joined by a link meet on 4 holes (30 x 30 mm square).
  link-fasteners:
    per: link
    parts:
      - {item: m3x16-screw, quantity: 4}
      - {item: m3-nut, quantity: 4}
