# A first-order lag for the FMI layer's own tests (closed-form solution):
#   y' = (k*u - y)/tau  ->  y(t+h) = k*u + (y(t) - k*u)*exp(-h/tau)   (exact for u held over the step)
#   u2 = 2*u (direct feedthrough), count = steps taken, clipped = |u| > u_max
model: FixtureLag
description: First-order lag y' = (k u - y)/tau with a direct-feedthrough output (test fixture)
cores: [fixture_lag]
default_experiment: {start: 0, stop: 1.0, step: 1.0e-3}
variables:
  - {name: tau, type: Real, causality: parameter, variability: fixed, start: 0.1, unit: s, description: time constant (> 0; a warning above 10 s)}
  - {name: k, type: Real, causality: parameter, variability: tunable, start: 2.0, description: gain}
  - {name: y0, type: Real, causality: parameter, variability: fixed, start: 0.0, unit: m, description: initial output}
  - {name: n_sub, type: Integer, causality: parameter, variability: fixed, start: 1, description: sub-steps per step (>= 1)}
  - {name: saturate, type: Boolean, causality: parameter, variability: fixed, start: false, description: clip u to +-u_max}
  - {name: u_max, type: Real, causality: parameter, variability: fixed, start: 1.0e3, description: "input limit; |u| > 1e6 discards the step"}
  - {name: u, type: Real, causality: input, variability: continuous, start: 0.0, description: input}
  - {name: y, type: Real, causality: output, variability: continuous, unit: m, description: lagged output, dependencies: []}
  - {name: u2, type: Real, causality: output, variability: continuous, description: 2 u (direct feedthrough), dependencies: [u]}
  - {name: count, type: Integer, causality: output, variability: discrete, description: steps taken}
  - {name: clipped, type: Boolean, causality: output, variability: discrete, description: "|u| > u_max"}
