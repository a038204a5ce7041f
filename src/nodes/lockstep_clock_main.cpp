// Node `lockstep_clock`: the nodelet active_yoke/LockstepClock as a plain node (see nodelet_as_node.h).
#include "active_yoke/ros/nodelet_as_node.h"

int main(int argc, char** argv) {
  return active_yoke::runNodeletAsNode(argc, argv, "lockstep_clock", "active_yoke/LockstepClock");
}
