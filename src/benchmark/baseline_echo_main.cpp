// Node `baseline_echo`: the nodelet active_yoke/BaselineEcho as a plain node (scripts/loop_benchmark's two-process baseline).
#include "active_yoke/ros/nodelet_as_node.h"

int main(int argc, char** argv) { return active_yoke::runNodeletAsNode(argc, argv, "baseline_echo", "active_yoke/BaselineEcho"); }
