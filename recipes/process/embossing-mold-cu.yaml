# Microchannel hot-embossing mold: nickel plated through SU-8 straight onto a 0.125 inch copper
# plate (dissertation Appendix A, fig A.1). The Cu plate is the cathode (no seed) and gives the
# nickel good adhesion and stiffness for repeated presses; the SU-8 mold is peeled off with
# Dynasolve 185 at 60 C. Nothing is released, so a non-removable SU-8 mold is acceptable here.
kind: process
name: embossing-mold-cu
title: Nickel microchannel embossing mold on a copper plate through SU-8
source: dissertation Appendix A (figs A.1, A.2), ch. 2.2.2, table 2.1
substrate:
  material: Cu
  diameter: 4 inch
  thickness: 0.125 inch
  conductive: true
  prep: {clean: degrease and micro-etch the copper plate}

resists:
  SU-8:
    tone: negative
    max_temperature: 150 degC
    removable: false
    remover: Dynasolve 185 at 60 C (peels the crosslinked mold)
    developer: SU-8 developer

layers:
  - name: L1
    purpose: microchannel ribs of the embossing mold
    gds: {layer: 1, datatype: 0}
    nickel_thickness: 50 um
    mold:
      resist: SU-8
      thickness: 60 um
      coats: 1
      soft_bake: {temperature: 95 degC, time: 20 min}
      post_exposure_bake: {temperature: 95 degC, time: 8 min}
      exposure: {tool: Karl Suss MA6, dose: 400 mJ/cm^2}
      develop: {developer: SU-8 developer, time: 8 min}
    cmp: {overplate: 5 um}   # "polish the whole plate" (fig A.1 c)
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
  - {step: strip SU-8 mold, chemical: Dynasolve 185, temperature: 60 degC, time: 2 h}
removes_oxide: false
releases_structures: false
