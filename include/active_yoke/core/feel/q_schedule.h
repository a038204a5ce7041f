// Scheduling on dynamic pressure: the gradient and the damping scale with q (or airspeed turned into q by the
// bridge) through a table interpolated linearly and held flat beyond its ends. Bumpless: q is low-passed
// (filter_time) before the table, so a jump of the input moves the scales along a first-order curve, and the
// table is continuous. Allocation-free.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>

namespace active_yoke {

struct QSchedulePoint {
  double q = 0.0;               // dynamic pressure [Pa], strictly increasing along the table
  double gradient_scale = 1.0;  // [-], > 0
  double damping_scale = 1.0;   // [-], > 0
};

constexpr std::size_t kMaxSchedulePoints = 8;

struct QScheduleConfig {
  std::array<QSchedulePoint, kMaxSchedulePoints> points{};
  std::size_t count = 0;     // 0: no schedule (scales 1)
  double filter_time = 0.5;  // low-pass of q [s], > 0
  double q_default = 0.0;    // q assumed before the first input [Pa], >= 0
};
std::optional<std::string> checkSchedule(const QScheduleConfig& c);

struct QScales {
  double gradient = 1.0;
  double damping = 1.0;
};
// The table at q (no filtering).
QScales scheduleAt(const QScheduleConfig& c, double q);
// The smallest and largest scales of the table (for the safety check).
QScales scheduleMin(const QScheduleConfig& c);
QScales scheduleMax(const QScheduleConfig& c);

class QSchedule {
 public:
  explicit QSchedule(const QScheduleConfig& c = {}) { configure(c); }
  void configure(const QScheduleConfig& c) { c_ = c; q_ = c.q_default; }
  // A new profile's table and filter time, keeping the filtered q (a profile switch must not jump q).
  void retarget(const QScheduleConfig& c) { c_ = c; }
  // One period dt [s] with the latest q [Pa] (a non-finite q holds the filter).
  void update(double dt, double q);
  QScales scales() const { return scheduleAt(c_, q_); }
  double filteredQ() const { return q_; }
  const QScheduleConfig& config() const { return c_; }

 private:
  QScheduleConfig c_;
  double q_ = 0.0;
};

}  // namespace active_yoke
