// Node `baseline_ping`: the nodelet active_yoke/BaselinePing as a plain node (scripts/loop_benchmark's two-process baseline).
#include "active_yoke/ros/nodelet_as_node.h"

int main(int argc, char** argv) { return active_yoke::runNodeletAsNode(argc, argv, "baseline_ping", "active_yoke/BaselinePing"); }
