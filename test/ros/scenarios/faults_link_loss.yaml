# Copilot hw/state not published for 0.012 s (12 cycles, below the monitor's 0.02 s state_timeout) from
# t = 2.6 s: the coupling loses the link and must fall back to independent with an alert.
stale_publishing: {t_start: 2.6, duration: 0.012}
