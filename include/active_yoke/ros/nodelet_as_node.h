// Plain-node form of a suite nodelet: loads the nodelet class in-process with nodelet::Loader (forwarding the
// command-line remappings), so the node and the nodelet run identical code. The node name becomes the nodelet
// name, so ~params and the private namespace are the same in both forms.
//
// Both this and the yoke's nodelet manager (yoke_manager) read ~realtime_priority before roscpp starts its
// threads and, when it is > 0, lock the process's memory and start roscpp's threads at SCHED_FIFO one below it,
// among them the poll thread that reads the TCP links: a control-path message (a state, a command, a verdict)
// that comes over TCP waits for that thread, which a busy machine delays by milliseconds at normal priority.
// The nodelet's own 1 kHz threads raise themselves to ~realtime_priority; its other threads stay normal.
#pragma once

namespace active_yoke {

// ros::init with `default_name`, load `nodelet_type` (e.g. "active_yoke/Controller"), spin. Returns the process
// exit code: 1 if the nodelet could not be loaded (its onInit() has already said why with ROS_FATAL).
int runNodeletAsNode(int argc, char** argv, const char* default_name, const char* nodelet_type);

// A nodelet manager (`manager` command of the nodelet package, with its load/unload services and
// ~num_worker_threads) whose process runs at ~realtime_priority - 1 as above.
int runNodeletManager(int argc, char** argv, const char* default_name);

}  // namespace active_yoke
