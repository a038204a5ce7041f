#include "active_yoke/core/can/sdo_client.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "active_yoke/core/can/cob_id.h"

namespace active_yoke {
namespace can {
namespace {

// Command specifier bytes (CiA 301 sec. 7.2.4.3).
constexpr std::uint8_t kAbort = 0x80;
constexpr std::uint8_t kUploadInitiate = 0x40;
constexpr std::uint8_t kUploadSegment = 0x60;  // | toggle << 4
constexpr std::uint8_t kDownloadSegmentedInitiate = 0x21;
constexpr std::uint8_t kDownloadExpedited = 0x23;  // | (4 - n) << 2

CanFrame requestFrame(std::uint8_t node_id, std::uint8_t cs, std::uint16_t index, std::uint8_t sub) {
  std::uint8_t d[8] = {cs, static_cast<std::uint8_t>(index), static_cast<std::uint8_t>(index >> 8), sub, 0, 0, 0, 0};
  return makeFrame(sdoRequestCobId(node_id), d, 8);
}

}  // namespace

const char* sdoStateName(SdoState state) {
  switch (state) {
    case SdoState::kIdle: return "idle";
    case SdoState::kBusy: return "busy";
    case SdoState::kDone: return "done";
    case SdoState::kAborted: return "aborted";
    case SdoState::kTimedOut: return "timed out";
  }
  return "?";
}

SdoClient::SdoClient(std::uint8_t node_id, double timeout_s) : node_id_(node_id), timeout_s_(timeout_s) {
  if (!validNodeId(node_id)) {
    throw std::invalid_argument("SDO node_id = " + std::to_string(node_id) + ": allowed 1..127");
  }
  if (!std::isfinite(timeout_s) || timeout_s <= 0.0) {
    throw std::invalid_argument("SDO timeout = " + std::to_string(timeout_s) + " s: must be finite and > 0 s");
  }
}

void SdoClient::begin(std::uint16_t index, std::uint8_t sub_index, bool upload, double now_s) {
  state_ = SdoState::kBusy;
  index_ = index;
  sub_index_ = sub_index;
  upload_ = upload;
  initiated_ = false;
  toggle_ = false;
  last_segment_sent_ = false;
  expected_size_ = 0;
  offset_ = 0;
  abort_code_ = 0;
  aborted_by_server_ = false;
  deadline_s_ = now_s + timeout_s_;
  if (upload) size_ = 0;
}

void SdoClient::transmit(const CanFrame& frame, double now_s, FrameSink& sink) {
  last_frame_ = frame;
  pending_ = !sink.send(frame);
  deadline_s_ = now_s + timeout_s_;
}

bool SdoClient::startUpload(std::uint16_t index, std::uint8_t sub_index, double now_s, FrameSink& sink) {
  if (busy()) return false;
  begin(index, sub_index, true, now_s);
  transmit(requestFrame(node_id_, kUploadInitiate, index, sub_index), now_s, sink);
  return true;
}

bool SdoClient::startDownload(std::uint16_t index, std::uint8_t sub_index, const std::uint8_t* data,
                              std::size_t size, double now_s, FrameSink& sink) {
  if (busy() || size == 0 || size > kMaxBytes || data == nullptr) return false;
  begin(index, sub_index, false, now_s);
  std::memcpy(buffer_, data, size);
  size_ = size;
  segmented_ = size > 4;
  CanFrame f;
  if (segmented_) {
    f = requestFrame(node_id_, kDownloadSegmentedInitiate, index, sub_index);
    putU32(f.data + 4, static_cast<std::uint32_t>(size));
  } else {
    f = requestFrame(node_id_, static_cast<std::uint8_t>(kDownloadExpedited | ((4 - size) << 2)), index, sub_index);
    std::memcpy(f.data + 4, data, size);
  }
  transmit(f, now_s, sink);
  return true;
}

bool SdoClient::startDownloadValue(std::uint16_t index, std::uint8_t sub_index, std::uint32_t value,
                                   std::size_t size, double now_s, FrameSink& sink) {
  if (size != 1 && size != 2 && size != 4) return false;
  std::uint8_t bytes[4];
  putU32(bytes, value);
  return startDownload(index, sub_index, bytes, size, now_s, sink);
}

std::uint32_t SdoClient::valueU32() const {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < size_ && i < 4; ++i) v |= static_cast<std::uint32_t>(buffer_[i]) << (8 * i);
  return v;
}

bool SdoClient::multiplexerMatches(const CanFrame& f) const {
  return getU16(f.data + 1) == index_ && f.data[3] == sub_index_;
}

void SdoClient::clientAbort(std::uint32_t code, FrameSink& sink) {
  CanFrame f = requestFrame(node_id_, kAbort, index_, sub_index_);
  putU32(f.data + 4, code);
  sink.send(f);  // best effort: the transfer is over whether or not the server hears it
  pending_ = false;
  state_ = code == sdo_abort::kTimeout ? SdoState::kTimedOut : SdoState::kAborted;
  abort_code_ = code;
  aborted_by_server_ = false;
}

void SdoClient::abort(std::uint32_t code, FrameSink& sink) {
  if (busy()) clientAbort(code, sink);
}

bool SdoClient::onFrame(const CanFrame& frame, double now_s, FrameSink& sink) {
  if (isErrorFrame(frame) || isExtended(frame) || isRemote(frame)) return false;
  if (frameId(frame) != sdoResponseCobId(node_id_)) return false;
  if (!busy() || frame.len != 8) {
    ++stray_;
    return false;
  }
  if (frame.data[0] == kAbort) {
    if (!multiplexerMatches(frame)) {
      ++stray_;
      return false;
    }
    state_ = SdoState::kAborted;
    abort_code_ = getU32(frame.data + 4);
    aborted_by_server_ = true;
    pending_ = false;
    return true;
  }
  if (upload_) {
    onUploadResponse(frame, now_s, sink);
  } else {
    onDownloadResponse(frame, now_s, sink);
  }
  return true;
}

void SdoClient::onUploadResponse(const CanFrame& f, double now_s, FrameSink& sink) {
  const std::uint8_t cs = f.data[0];
  const std::uint8_t scs = cs >> 5;
  if (!initiated_) {
    if (scs != 2) return clientAbort(sdo_abort::kInvalidCommand, sink);
    if (!multiplexerMatches(f)) {
      ++stray_;
      return;
    }
    const bool expedited = cs & 0x02;
    const bool size_indicated = cs & 0x01;
    if (expedited) {
      const std::size_t n = size_indicated ? 4u - ((cs >> 2) & 0x3u) : 4u;
      std::memcpy(buffer_, f.data + 4, n);
      size_ = n;
      pending_ = false;
      state_ = SdoState::kDone;
      return;
    }
    expected_size_ = size_indicated ? getU32(f.data + 4) : 0;
    if (expected_size_ > kMaxBytes) return clientAbort(sdo_abort::kOutOfMemory, sink);
    initiated_ = true;
    toggle_ = false;
    transmit(requestFrame(node_id_, kUploadSegment, 0, 0), now_s, sink);
    return;
  }
  if (scs != 0) return clientAbort(sdo_abort::kInvalidCommand, sink);
  if (((cs & 0x10) != 0) != toggle_) return clientAbort(sdo_abort::kToggleBit, sink);
  const std::size_t n = 7u - ((cs >> 1) & 0x7u);
  if (size_ + n > kMaxBytes || (expected_size_ != 0 && size_ + n > expected_size_)) {
    return clientAbort(size_ + n > kMaxBytes ? sdo_abort::kOutOfMemory : sdo_abort::kLengthTooHigh, sink);
  }
  std::memcpy(buffer_ + size_, f.data + 1, n);
  size_ += n;
  if (cs & 0x01) {
    if (expected_size_ != 0 && size_ != expected_size_) return clientAbort(sdo_abort::kLengthTooLow, sink);
    pending_ = false;
    state_ = SdoState::kDone;
    return;
  }
  toggle_ = !toggle_;
  transmit(requestFrame(node_id_, static_cast<std::uint8_t>(kUploadSegment | (toggle_ ? 0x10 : 0)), 0, 0), now_s,
           sink);
}

void SdoClient::sendDownloadSegment(double now_s, FrameSink& sink) {
  const std::size_t n = size_ - offset_ < 7 ? size_ - offset_ : 7;
  const bool last = offset_ + n == size_;
  std::uint8_t d[8] = {0};
  d[0] = static_cast<std::uint8_t>((toggle_ ? 0x10 : 0) | ((7 - n) << 1) | (last ? 1 : 0));
  std::memcpy(d + 1, buffer_ + offset_, n);
  offset_ += n;
  last_segment_sent_ = last;
  transmit(makeFrame(sdoRequestCobId(node_id_), d, 8), now_s, sink);
}

void SdoClient::onDownloadResponse(const CanFrame& f, double now_s, FrameSink& sink) {
  const std::uint8_t cs = f.data[0];
  const std::uint8_t scs = cs >> 5;
  if (!initiated_) {
    if (scs != 3) return clientAbort(sdo_abort::kInvalidCommand, sink);
    if (!multiplexerMatches(f)) {
      ++stray_;
      return;
    }
    if (!segmented_) {
      pending_ = false;
      state_ = SdoState::kDone;
      return;
    }
    initiated_ = true;
    toggle_ = false;
    sendDownloadSegment(now_s, sink);
    return;
  }
  if (scs != 1) return clientAbort(sdo_abort::kInvalidCommand, sink);
  if (((cs & 0x10) != 0) != toggle_) return clientAbort(sdo_abort::kToggleBit, sink);
  if (last_segment_sent_) {
    pending_ = false;
    state_ = SdoState::kDone;
    return;
  }
  toggle_ = !toggle_;
  sendDownloadSegment(now_s, sink);
}

void SdoClient::poll(double now_s, FrameSink& sink) {
  if (!busy()) return;
  if (pending_) pending_ = !sink.send(last_frame_);
  if (now_s >= deadline_s_) clientAbort(sdo_abort::kTimeout, sink);
}

const char* SdoClient::describe(char* buf, std::size_t size) const {
  if (size == 0) return buf;
  const char* op = upload_ ? "read" : "write";
  switch (state_) {
    case SdoState::kAborted:
    case SdoState::kTimedOut:
      std::snprintf(buf, size, "node %u %s 0x%04X:%02X: %s: 0x%08X %s", node_id_, op, index_, sub_index_,
                    state_ == SdoState::kTimedOut ? "no response (timeout)"
                                                  : (aborted_by_server_ ? "aborted by the server" : "aborted by the client"),
                    abort_code_, sdoAbortText(abort_code_));
      break;
    case SdoState::kDone:
      std::snprintf(buf, size, "node %u %s 0x%04X:%02X: done (%zu byte%s)", node_id_, op, index_, sub_index_, size_,
                    size_ == 1 ? "" : "s");
      break;
    default:
      std::snprintf(buf, size, "node %u %s 0x%04X:%02X: %s", node_id_, op, index_, sub_index_, sdoStateName(state_));
      break;
  }
  return buf;
}

}  // namespace can
}  // namespace active_yoke
