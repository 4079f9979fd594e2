# Monitor configuration used with the shipped banks (helisim calibrate/fdi --config; a scenario's fdi:
# section takes the same keys). The seed paper's first-crossing threshold on each channel's residual
# R = m (c - c^)^2, plus each channel's frozen-sensor twin <channel>.flat: 1 / (R averaged over 1 s).
# A sensor stuck at its last value, or scaled down, is predicted too well by its own observer (the
# observer follows its sensor), so its error energy collapses instead of rising.
detector: {type: threshold, persistence: 1}
collapse_window: 1.0
