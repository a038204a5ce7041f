# test/ros/config_loading.test: a valid yoke configuration of the required keys only (the rest take their defaults).
plant: {k: 800, f: 2.5, Jm: 0.16, Jy: 0.03, gear_ratio: 100}
rate_hz: 1000
motor_kt: 0.1
