# Monitor configuration used with the shipped banks (helisim calibrate/fdi --config; a scenario's fdi:
# section takes the same keys). The seed paper's first-crossing threshold on each channel's residual
# R = m (c - c^)^2, plus each channel's frozen-sensor twin <channel>.flat: 1 / (energy of the sensor's
# own second differences, averaged over 1 s and at least 30 samples). A live sensor never falls below
# its noise floor; a stuck one gives exactly 0, a factor f scales the energy by f^2. The observer
# cannot show these faults: it follows its sensor, so its error R does not grow.
detector: {type: threshold, persistence: 1}
collapse_window: 1.0
collapse_of: increment   # or error: 1 / (R averaged), the observer's error collapsing
