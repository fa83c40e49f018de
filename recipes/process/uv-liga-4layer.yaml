# Four-layer UV-LIGA nickel process (dissertation ch. 2.2.3, fig 2.20, table 2.1; layer stack ch. 3.1).
kind: process
name: uv-liga-4layer
title: Four-layer UV-LIGA nickel on Si/SiO2 through AZ9245 molds
source: dissertation ch. 2.2.3 (fig 2.20), table 2.1, ch. 3.1
substrate:
  material: Si
  diameter: 4 inch
  thickness: 525 um
  oxide: {material: SiO2, thickness: 2 um}
  prep: {clean: acetone/IPA rinse, dehydration_bake: 120 degC}

resists:
  AZ9245:
    tone: positive
    # Reflow of patterned AZ molds below later layers: the recipe keeps every
    # bake and the bath at or below 60 C while a patterned mold is on the wafer (ch. 2.2.3).
    max_temperature: 60 degC
    removable: true
    remover: acetone
    developer: AZ 400K 1:4

layers:
  - name: L1
    purpose: anchors, bond pads, dimples, platform support needle
    gds: {layer: 1, datatype: 0}
    nickel_thickness: 10 um
    seed:
      - {material: Ti, thickness: 300 angstrom, method: sputter}
      - {material: Cu, thickness: 3000 angstrom, method: sputter}
    mold:
      resist: AZ9245
      thickness: 12 um
      coats: 1
      soft_bake: {temperature: 60 degC, time: 30 min}
      exposure: {tool: Karl Suss MA6, dose: 600 mJ/cm^2}
      develop: {developer: AZ 400K 1:4, time: 4 min}
    cmp: {overplate: 1 um}
    hard_bake: {temperature: 60 degC, time: 8 h}
    rules: {min_width: 10 um, min_space: 10 um}
    mask_tone: digitized data clear   # positive resist: drawn nickel is clear on the mask
  - name: L2
    purpose: V-beam actuators, slider, prismatic joints, circuits, bond pads, cap anchors, in-plane joints
    gds: {layer: 2, datatype: 0}
    nickel_thickness: 20 um
    seed:
      - {material: Cu, thickness: 5000 angstrom, method: sputter}
    mold:
      resist: AZ9245
      thickness: 22 um
      coats: 2
      soft_bake: {temperature: 60 degC, time: 45 min}
      exposure: {tool: Karl Suss MA6, dose: 1100 mJ/cm^2}
      develop: {developer: AZ 400K 1:4, time: 8 min}
    cmp: {overplate: 2 um}
    hard_bake: {temperature: 60 degC, time: 8 h}
    rules: {min_width: 10 um, min_space: 10 um}
    mask_tone: digitized data clear   # positive resist: drawn nickel is clear on the mask
  - name: L3
    purpose: out-of-plane compliant joints, cap anchors
    gds: {layer: 3, datatype: 0}
    nickel_thickness: 5 um
    seed:
      - {material: Cu, thickness: 5000 angstrom, method: sputter}
    mold:
      resist: AZ9245
      thickness: 7 um
      coats: 1
      soft_bake: {temperature: 60 degC, time: 30 min}
      exposure: {tool: Karl Suss MA6, dose: 450 mJ/cm^2}
      develop: {developer: AZ 400K 1:4, time: 3 min}
    cmp: {overplate: 1 um}
    hard_bake: {temperature: 60 degC, time: 8 h}
    rules: {min_width: 10 um, min_space: 10 um}
    mask_tone: digitized data clear   # positive resist: drawn nickel is clear on the mask
  - name: L4
    purpose: slider caps, prismatic joint caps, platform
    gds: {layer: 4, datatype: 0}
    nickel_thickness: 20 um
    seed:
      - {material: Cu, thickness: 5000 angstrom, method: sputter}
    mold:
      resist: AZ9245
      thickness: 22 um
      coats: 2
      soft_bake: {temperature: 60 degC, time: 45 min}
      exposure: {tool: Karl Suss MA6, dose: 1100 mJ/cm^2}
      develop: {developer: AZ 400K 1:4, time: 8 min}
    cmp: {overplate: 2 um}
    rules: {min_width: 10 um, min_space: 10 um}
    mask_tone: digitized data clear   # positive resist: drawn nickel is clear on the mask

bath:
  chemistry: nickel sulfamate
  vendor: Technic Inc.
  volume: 4 L
  composition:
    nickel_sulfamate: 320 g/L
    nickel_metal: 77 g/L
    nickel_bromide: 45 g/L
    boric_acid: 30 g/L
  pH: {min: 4.0, max: 4.2}
  temperature: 40 degC
  current_density: 50 A/m^2
  current_density_reason: >-
    Low current density for near-zero deposit stress and good leveling in high-aspect-ratio
    molds (ch. 2.2.1, fig 2.15); LIGA plates far below the vendor's 2-8 A/dm^2 window.
  cathode_efficiency: 97 %
  anode: {type: sulfur-depolarized nickel, soluble: true, area: 50 cm^2}
  agitation: magnetic stirrer
  heating: hot plate under the tank
  plating_out: {dummy_cathode_area: 25 cm^2, current_density: 5 A/m^2, time: 3 h}

plating:
  thieves: 0 cm^2
  fixtures: 0 cm^2
  stress_strip: {area: 7.74 cm^2, channel: separate}

release:
  - {step: strip molds, chemical: acetone, temperature: 23 degC, time: 2 h}
  - {step: copper etch, chemical: "NH4OH:H2O2 50:1", temperature: 23 degC, time: 5 min}
  - {step: titanium etch, chemical: Transene TFT, temperature: 23 degC, time: 1 min}
  - {step: dry, method: supercritical CO2}
removes_oxide: false
releases_structures: true   # the L1-L3 AZ molds are the sacrificial layers under L2-L4
