# Two-layer nickel through SU-8 molds (dissertation ch. 2.2.2, fig 2.19). Shipped as the
# counter-example: crosslinked SU-8 is the sacrificial layer under layer 2 and cannot be removed
# (Nanostrip attacks the Cu seed and the nickel; Dynasolve 185 only peels it), so the planner
# reports an error (rule resist.sacrificial_removable). Thicknesses follow the meso-scale motor
# of fig 2.18 (anchors in layer 1, thick actuators and slider in layer 2).
kind: process
name: su8-2layer
title: Two-layer UV-LIGA nickel through SU-8 molds (not releasable)
source: dissertation ch. 2.2.2 (figs 2.18, 2.19), ch. 2.2.4, table 2.1
substrate:
  material: Si
  diameter: 4 inch
  thickness: 525 um
  oxide: {material: SiO2, thickness: 2 um}
  prep: {clean: acetone/IPA rinse, dehydration_bake: 120 degC}

resists:
  SU-8:
    tone: negative
    # Crosslinked epoxy: stable well above the bakes; the problem is removal, not reflow.
    max_temperature: 150 degC
    removable: false
    remover: Nanostrip
    developer: SU-8 developer
    note: shrinks up to 7.5 % after post bake (ch. 2.2.2)

layers:
  - name: L1
    purpose: anchors suspending the thermal actuators
    gds: {layer: 1, datatype: 0}
    nickel_thickness: 20 um
    seed:
      - {material: Ti, thickness: 300 angstrom, method: sputter}
      - {material: Cu, thickness: 3000 angstrom, method: sputter}
    mold:
      resist: SU-8
      thickness: 25 um
      coats: 1
      soft_bake: {temperature: 95 degC, time: 10 min}
      post_exposure_bake: {temperature: 95 degC, time: 5 min}
      exposure: {tool: Karl Suss MA6, dose: 250 mJ/cm^2}
      develop: {developer: SU-8 developer, time: 5 min}
    cmp: {overplate: 2 um}
    rules: {min_width: 10 um, min_space: 10 um}
    mask_tone: chrome
  - name: L2
    purpose: linear motor slider and thermal actuators
    gds: {layer: 2, datatype: 0}
    nickel_thickness: 50 um
    seed:
      - {material: Cu, thickness: 5000 angstrom, method: sputter}
    mold:
      resist: SU-8
      thickness: 55 um
      coats: 1
      soft_bake: {temperature: 95 degC, time: 20 min}
      post_exposure_bake: {temperature: 95 degC, time: 8 min}
      exposure: {tool: Karl Suss MA6, dose: 400 mJ/cm^2}
      develop: {developer: SU-8 developer, time: 8 min}
    cmp: {overplate: 2 um}
    rules: {min_width: 10 um, min_space: 10 um}
    mask_tone: chrome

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
  - {step: strip SU-8 molds, chemical: Nanostrip, temperature: 23 degC, time: 2 h}
  - {step: copper etch, chemical: "NH4OH:H2O2 50:1", temperature: 23 degC, time: 5 min}
  - {step: titanium etch, chemical: Transene TFT, temperature: 23 degC, time: 1 min}
removes_oxide: false
releases_structures: true
