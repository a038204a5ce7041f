// Node `manager` of a yoke: a nodelet manager whose threads run above the machine's normal load when
// ~realtime_priority is set (see nodelet_as_node.h).
#include "active_yoke/ros/nodelet_as_node.h"

int main(int argc, char** argv) { return active_yoke::runNodeletManager(argc, argv, "manager"); }
