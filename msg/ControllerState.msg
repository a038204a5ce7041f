# Internal state of one yoke's controller, published once per cycle.
std_msgs/Header header
uint64 cycle
string controller        # name of the inner position controller (e.g. "pd", "hinf_paper")
bool enabled             # false while holding (disabled, tripped, or waiting for the first state)
float64 fade             # admittance fade-in factor, 0..1 [-]
float64 theta_ref        # admittance output, position reference [rad]
float64 omega_ref        # admittance state, reference rate [rad/s]
float64 tracking_error   # theta_ref - theta_y [rad]
float64 torque_command   # commanded motor torque after the torque limit [N.m]
bool saturated           # the torque limit was active this cycle
float64 torque_input     # tared measured torque fed to the admittance [N.m]
float64 external_torque  # coupling torque added at the admittance input [N.m]
float64 Ja               # apparent inertia in force: the FELT one with yoke compensation, else the admittance model's [kg.m^2]
float64 Da               # apparent damping in force [N.m.s/rad]
float64 Ka               # apparent stiffness in force [N.m/rad]
bool yoke_compensated     # admittance.compensate_yoke: Ja is the felt inertia, the admittance model runs Ja_internal
float64 Ja_internal      # the admittance model's inertia in force: Ja - plant.Jy with compensation, Ja without [kg.m^2]
float64 compensation_lead  # theta_ref = (admittance model's theta) + this * omega_ref; 0 without compensation [s]
