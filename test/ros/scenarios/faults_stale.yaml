# hw/state not published for 0.035 s (35 cycles) from t = 0.8 s; state_timeout is 0.02 s.
stale_publishing: {t_start: 0.8, duration: 0.035}
