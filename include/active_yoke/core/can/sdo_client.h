// CiA 301 SDO client for one server node: expedited and segmented upload (read) and download (write), one
// request at a time, as a non-blocking state machine. Nothing here waits: start*() sends the first frame,
// onFrame() advances on the server's responses, poll(now) retransmits a frame a full TX queue refused and
// aborts with 0x05040000 when a response is later than the timeout. Time is any monotonic clock [s].
// The caller runs it off the cycle thread (start-up configuration, diagnostics); the cycle never waits on it.
#pragma once

#include <cstddef>
#include <cstdint>

#include "active_yoke/core/can/can_frame.h"
#include "active_yoke/core/can/sdo_abort.h"

namespace active_yoke {
namespace can {

enum class SdoState {
  kIdle,      // no request yet
  kBusy,      // a request is in progress
  kDone,      // the last request completed (upload data in data()/size())
  kAborted,   // the server aborted, or the client aborted on a protocol error (abortCode())
  kTimedOut,  // no response within the timeout; abort 0x05040000 was sent
};

const char* sdoStateName(SdoState state);

class SdoClient {
 public:
  static constexpr std::size_t kMaxBytes = 256;  // largest object transferred [bytes]

  // node_id 1..127; timeout_s finite > 0 [s], the longest wait for each response frame.
  // Throws std::invalid_argument naming the parameter, value and allowed range.
  SdoClient(std::uint8_t node_id, double timeout_s);

  // False (nothing sent) while a request is busy, or for size 0 / size > kMaxBytes (download).
  bool startUpload(std::uint16_t index, std::uint8_t sub_index, double now_s, FrameSink& sink);
  bool startDownload(std::uint16_t index, std::uint8_t sub_index, const std::uint8_t* data, std::size_t size,
                     double now_s, FrameSink& sink);
  // Writes an integer of `size` = 1, 2 or 4 bytes, little-endian.
  bool startDownloadValue(std::uint16_t index, std::uint8_t sub_index, std::uint32_t value, std::size_t size,
                          double now_s, FrameSink& sink);

  // Every received frame may be offered; true if it was this server's SDO response (0x580 + node) and was
  // used. A response naming another object than the one asked (a late answer to an aborted request) is
  // ignored and counted (strayResponses()).
  bool onFrame(const CanFrame& frame, double now_s, FrameSink& sink);
  // Retransmits a refused frame, and times the request out.
  void poll(double now_s, FrameSink& sink);

  // Aborts the busy request (sends the abort frame with `code`); no-op when not busy.
  void abort(std::uint32_t code, FrameSink& sink);

  SdoState state() const { return state_; }
  bool busy() const { return state_ == SdoState::kBusy; }
  std::uint8_t nodeId() const { return node_id_; }
  std::uint16_t index() const { return index_; }
  std::uint8_t subIndex() const { return sub_index_; }
  bool isUpload() const { return upload_; }
  std::uint32_t abortCode() const { return abort_code_; }  // 0 unless kAborted / kTimedOut
  bool abortedByServer() const { return aborted_by_server_; }
  const std::uint8_t* data() const { return buffer_; }
  std::size_t size() const { return size_; }
  // The uploaded bytes as a little-endian unsigned integer (first 4 bytes at most).
  std::uint32_t valueU32() const;
  std::uint64_t strayResponses() const { return stray_; }

  // "node 1 write 0x6060:00: aborted by the server: 0x06020000 object does not exist ..." or
  // "node 1 read 0x6061:00: done (1 byte)". Into buf, always NUL-terminated; returns buf.
  const char* describe(char* buf, std::size_t size) const;

 private:
  void begin(std::uint16_t index, std::uint8_t sub_index, bool upload, double now_s);
  void transmit(const CanFrame& frame, double now_s, FrameSink& sink);
  void clientAbort(std::uint32_t code, FrameSink& sink);
  void onUploadResponse(const CanFrame& f, double now_s, FrameSink& sink);
  void onDownloadResponse(const CanFrame& f, double now_s, FrameSink& sink);
  void sendDownloadSegment(double now_s, FrameSink& sink);
  bool multiplexerMatches(const CanFrame& f) const;

  std::uint8_t node_id_;
  double timeout_s_;
  SdoState state_ = SdoState::kIdle;
  std::uint16_t index_ = 0;
  std::uint8_t sub_index_ = 0;
  bool upload_ = false;
  bool segmented_ = false;
  bool initiated_ = false;  // the initiate response came (segments follow)
  bool toggle_ = false;
  bool last_segment_sent_ = false;
  std::size_t expected_size_ = 0;  // upload: size the server indicated (0: not indicated)
  std::size_t offset_ = 0;         // download: bytes already sent
  std::uint8_t buffer_[kMaxBytes] = {};
  std::size_t size_ = 0;
  std::uint32_t abort_code_ = 0;
  bool aborted_by_server_ = false;
  double deadline_s_ = 0.0;
  bool pending_ = false;  // last_frame_ still to be (re)sent
  CanFrame last_frame_{};
  std::uint64_t stray_ = 0;
};

}  // namespace can
}  // namespace active_yoke
