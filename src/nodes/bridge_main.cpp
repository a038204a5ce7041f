// Node `bridge`: the nodelet active_yoke/Bridge as a plain node (see nodelet_as_node.h).
#include "active_yoke/ros/nodelet_as_node.h"

int main(int argc, char** argv) { return active_yoke::runNodeletAsNode(argc, argv, "bridge", "active_yoke/Bridge"); }
