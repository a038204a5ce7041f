// CiA 301 SDO server over an ObjectDictionary, for the virtual devices: expedited and segmented upload and
// download, with the standard abort codes, plus fault injection (an abort for a chosen object, or silence).
#pragma once

#include <cstddef>
#include <cstdint>

#include "active_yoke/core/can/can_frame.h"
#include "active_yoke/core/can/object_dictionary.h"

namespace active_yoke {
namespace can {

class SdoServer {
 public:
  static constexpr std::size_t kMaxBytes = 256;

  SdoServer(std::uint8_t node_id, ObjectDictionary& od);

  // True if `frame` was a request to this server (0x600 + node); the response goes to `sink`.
  bool onFrame(const CanFrame& frame, FrameSink& sink);

  // Fault injection: every request for (index, sub) is answered with abort `code` (0 clears it).
  void setAbort(std::uint16_t index, std::uint8_t sub, std::uint32_t code);
  // Fault injection: a download of (index, sub) is acknowledged, but the object then holds `value` (a drive that
  // clamps a limit or keeps a read-only copy silently); `keep` false clears it.
  void setKeptValue(std::uint16_t index, std::uint8_t sub, std::uint32_t value, bool keep = true) {
    kept_index_ = index;
    kept_sub_ = sub;
    kept_value_ = value;
    keep_ = keep;
  }
  // Fault injection: requests are not answered at all.
  void setSilent(bool silent) { silent_ = silent; }
  std::uint64_t requests() const { return requests_; }

 private:
  void abort(std::uint16_t index, std::uint8_t sub, std::uint32_t code, FrameSink& sink);
  void respond(const std::uint8_t* d, FrameSink& sink);

  std::uint8_t node_id_;
  ObjectDictionary& od_;
  enum class Mode { kIdle, kUploading, kDownloading } mode_ = Mode::kIdle;
  std::uint16_t index_ = 0;
  std::uint8_t sub_ = 0;
  bool toggle_ = false;
  std::uint8_t buffer_[kMaxBytes] = {};
  std::size_t size_ = 0;
  std::size_t offset_ = 0;
  std::size_t expected_ = 0;
  std::uint16_t abort_index_ = 0;
  std::uint8_t abort_sub_ = 0;
  std::uint32_t abort_code_ = 0;
  std::uint16_t kept_index_ = 0;
  std::uint8_t kept_sub_ = 0;
  std::uint32_t kept_value_ = 0;
  bool keep_ = false;
  bool silent_ = false;
  std::uint64_t requests_ = 0;
};

}  // namespace can
}  // namespace active_yoke
