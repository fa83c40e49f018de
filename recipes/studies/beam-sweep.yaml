# Design sweep of the V-beam actuator set (fig 4.11 as a grid): length and pairs on a grid, with
# the wedge friction as the Monte Carlo nuisance, evaluated by the full verification run.
kind: study
name: beam-sweep
title: V-beam length x pairs with friction uncertainty
design: micromanipulator
evaluator: verify
samples: 8
seed: 43
grid:
  actuator.beam_length: {start: 2800 um, stop: 3600 um, step: 200 um}
  actuator.n_pairs: [1, 2, 3]
vary:
  motor.friction: {distribution: lognormal, median: 0.53, sigma: 0.1}
