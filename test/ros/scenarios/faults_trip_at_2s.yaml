# 20 A added to the copilot's reported current from t = 2.0 s on (peak limit 12 A for 0.02 s -> the monitor trips
# at about 2.02 s and the cause never clears): a tripped copilot in rigid coupling.
current_spike: {t_start: 2.0, duration: 1000.0, amplitude: 20.0}
