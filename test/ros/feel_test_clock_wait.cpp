// Issue 20: the lockstep clock holds cycle 0 until its recorder subscribes, however its onInit and its check
// timer interleave. onInit runs on the nodelet manager's thread; the timer's callbacks run on the nodelet's own
// queue, from the moment the timer exists. The clock used to set the start of its wait for the recorder after it
// had started that timer: a timer expiry run before that line saw a wait started at 0 s, took it for a timeout of
// wait_for_subscriber_timeout (600 s in feel_test.launch) and released cycle 0 without the recorder
// (feel_test_wrong_bench then lost its first cycles once on a loaded machine).
//
// The test makes that interleaving certain instead of waiting for a loaded machine to produce it: it loads the
// clock nodelet in this process with a callback queue of its own (served by a thread of the test), and a log
// appender that, when onInit logs its start-up line on the manager's thread, waits for the check timer's first
// expiry to be queued and runs it right there, as the nodelet's worker thread may at that moment. Then nobody
// subscribes to /pilot/hw/state for 2 s: the clock must have published t_0 once only (held); once this node
// subscribes, the clock must re-send t_0 (released).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <thread>

#include <ros/callback_queue.h>
#include <ros/console.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include "active_yoke/YokeState.h"
#include "active_yoke/ros/lockstep_clock_nodelet.h"

namespace {

constexpr const char* kClockName = "/feel_test_clock";

class RunQueueAtStartupLine : public ros::console::LogAppender {
 public:
  RunQueueAtStartupLine(ros::CallbackQueue* queue, std::thread::id init_thread) : queue_(queue), init_(init_thread) {}
  void log(ros::console::Level, const char* str, const char*, const char*, int) override {
    if (std::this_thread::get_id() != init_ || done_ || std::strstr(str, "lockstep_clock: T = ") == nullptr) return;
    done_ = true;
    // The check timer fires 10 ms after it was created (wall); allow a loaded machine 20 s for it.
    for (int i = 0; i < 2000 && queue_->isEmpty(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ran_timer_ = !queue_->isEmpty();
    queue_->callAvailable();  // the nodelet's callbacks, here, before onInit goes on
  }
  bool ranTimer() const { return ran_timer_; }

 private:
  ros::CallbackQueue* queue_;
  std::thread::id init_;
  bool done_ = false;
  bool ran_timer_ = false;
};

}  // namespace

TEST(FeelTestClockWait, CycleZeroIsHeldForTheRecorderWhateverTheInterleaving) {
  ros::NodeHandle nh;
  std::atomic<int> clocks{0};
  ros::Subscriber clock_sub =
      nh.subscribe<rosgraph_msgs::Clock>("/clock", 100, [&](const rosgraph_msgs::Clock::ConstPtr&) { ++clocks; });
  ros::AsyncSpinner spinner(1);  // this node's own callbacks (/clock)
  spinner.start();

  ros::param::set(std::string(kClockName) + "/yokes", std::vector<std::string>{"pilot"});
  ros::param::set(std::string(kClockName) + "/rate_hz", 1000.0);
  ros::param::set(std::string(kClockName) + "/wait_for_subscriber", ros::this_node::getName());
  ros::param::set(std::string(kClockName) + "/wait_for_subscriber_timeout", 600.0);

  ros::CallbackQueue queue;  // the nodelet's single-threaded queue
  RunQueueAtStartupLine appender(&queue, std::this_thread::get_id());
  ros::console::register_appender(&appender);
  active_yoke::LockstepClockNodelet clock;
  clock.init(kClockName, {}, {}, &queue, &queue);
  ros::console::deregister_appender(&appender);
  ASSERT_TRUE(appender.ranTimer()) << "the check timer never fired during onInit's start-up line";

  std::atomic<bool> run{true};
  std::thread worker([&] {
    while (run) queue.callAvailable(ros::WallDuration(0.01));
  });

  // The clock's /clock publication connects to this node within a second or two; t_0 is published once at
  // start (possibly before the connection) and not again while held.
  const auto wait_for = [&](double seconds, int at_least) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end && clocks < at_least)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  };
  for (int i = 0; i < 3000 && clock_sub.getNumPublishers() == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_GT(clock_sub.getNumPublishers(), 0u) << "/clock of the clock nodelet never connected";
  const int before = clocks;
  wait_for(2.0, before + 1);  // 2 s: four times the clock's 0.5 s connection settle after a release
  EXPECT_EQ(clocks, before) << "the clock released cycle 0 with nobody subscribed to /pilot/hw/state";

  // The recorder (this node) subscribes: cycle 0 is re-sent (released), then every 0.5 s as nobody answers it.
  const boost::function<void(const active_yoke::YokeState::ConstPtr&)> ignore = [](const active_yoke::YokeState::ConstPtr&) {};
  ros::Subscriber recorder = nh.subscribe<active_yoke::YokeState>("/pilot/hw/state", 1, ignore);
  wait_for(60.0, before + 1);
  EXPECT_GE(clocks, before + 1) << "the clock did not release cycle 0 once the recorder subscribed";

  run = false;
  worker.join();
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "feel_test_clock_wait");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
