# 20 A added to the reported current from t = 0.8 s on (the cause never clears during the test).
current_spike: {t_start: 0.8, duration: 1000.0, amplitude: 20.0}
