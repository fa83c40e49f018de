# One-layer UV-LIGA nickel through an AZ9245 mold, released by etching the 2 um SiO2 with HF
# (dissertation ch. 2.2.3, fig 2.23: one plating run forms a suspended structure; ch. 2.2.4: HF
# also attacks Ti, so keep anchors large or use Cr as the adhesion layer).
kind: process
name: uv-liga-1layer-oxide
title: One-layer UV-LIGA nickel on Si/SiO2 with an oxide sacrificial layer and HF release
source: dissertation ch. 2.2.3 (fig 2.23), ch. 2.2.4, table 2.1
substrate:
  material: Si
  diameter: 4 inch
  thickness: 525 um
  oxide: {material: SiO2, thickness: 2 um}
  prep: {clean: acetone/IPA rinse, dehydration_bake: 120 degC}

resists:
  AZ9245:
    tone: positive
    max_temperature: 60 degC
    removable: true
    remover: acetone
    developer: AZ 400K 1:4

layers:
  - name: L1
    purpose: V-beam actuators, slider, anchors and pads in one plated layer (suspended over the oxide)
    gds: {layer: 1, datatype: 0}
    nickel_thickness: 40 um
    seed:
      - {material: Ti, thickness: 300 angstrom, method: sputter}
      - {material: Cu, thickness: 3000 angstrom, method: sputter}
    mold:
      resist: AZ9245
      thickness: 45 um
      coats: 4
      soft_bake: {temperature: 60 degC, time: 60 min}
      exposure: {tool: Karl Suss MA6, dose: 2200 mJ/cm^2}
      develop: {developer: AZ 400K 1:4, time: 16 min}
    cmp: {overplate: 2 um}   # "polish if necessary" (fig 2.23 c)
    rules: {min_width: 10 um, min_space: 10 um}
    mask_tone: digitized data clear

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
  - {step: strip mold, chemical: acetone, temperature: 23 degC, time: 2 h}
  - {step: copper etch, chemical: "NH4OH:H2O2 50:1", temperature: 23 degC, time: 5 min}
  - {step: titanium etch, chemical: Transene TFT, temperature: 23 degC, time: 1 min}
  - {step: oxide etch (sacrificial SiO2), chemical: HF 49 %, temperature: 23 degC, time: 20 min}
  - {step: dry, method: supercritical CO2}
removes_oxide: true
releases_structures: true
