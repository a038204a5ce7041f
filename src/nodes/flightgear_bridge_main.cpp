// Node `flightgear_bridge`: the nodelet active_yoke/FlightGearBridge as a plain node (see nodelet_as_node.h).
#include "active_yoke/ros/nodelet_as_node.h"

int main(int argc, char** argv) {
  return active_yoke::runNodeletAsNode(argc, argv, "flightgear_bridge", "active_yoke/FlightGearBridge");
}
