#include "active_yoke/core/can/sdo_server.h"

#include <cstring>

#include "active_yoke/core/can/cob_id.h"
#include "active_yoke/core/can/sdo_abort.h"

namespace active_yoke {
namespace can {

SdoServer::SdoServer(std::uint8_t node_id, ObjectDictionary& od) : node_id_(node_id), od_(od) {}

void SdoServer::setAbort(std::uint16_t index, std::uint8_t sub, std::uint32_t code) {
  abort_index_ = index;
  abort_sub_ = sub;
  abort_code_ = code;
}

void SdoServer::respond(const std::uint8_t* d, FrameSink& sink) { sink.send(makeFrame(sdoResponseCobId(node_id_), d, 8)); }

void SdoServer::abort(std::uint16_t index, std::uint8_t sub, std::uint32_t code, FrameSink& sink) {
  std::uint8_t d[8] = {0x80, static_cast<std::uint8_t>(index), static_cast<std::uint8_t>(index >> 8), sub, 0, 0, 0, 0};
  putU32(d + 4, code);
  respond(d, sink);
  mode_ = Mode::kIdle;
}

bool SdoServer::onFrame(const CanFrame& f, FrameSink& sink) {
  if (isErrorFrame(f) || isExtended(f) || isRemote(f) || frameId(f) != sdoRequestCobId(node_id_)) return false;
  ++requests_;
  if (silent_) return true;
  if (f.len != 8) return true;  // not a valid SDO request: ignored
  const std::uint8_t cs = f.data[0];
  const std::uint8_t ccs = cs >> 5;
  const std::uint16_t index = getU16(f.data + 1);
  const std::uint8_t sub = f.data[3];
  std::uint8_t d[8] = {0};
  if (ccs == 4) {  // abort from the client
    mode_ = Mode::kIdle;
    return true;
  }
  if ((ccs == 1 || ccs == 2) && abort_code_ != 0 && index == abort_index_ && sub == abort_sub_) {
    abort(index, sub, abort_code_, sink);
    return true;
  }
  switch (ccs) {
    case 2: {  // initiate upload
      std::size_t n = 0;
      const std::uint32_t code = od_.read(index, sub, buffer_, sizeof buffer_, n);
      if (code != 0) return abort(index, sub, code, sink), true;
      d[1] = f.data[1];
      d[2] = f.data[2];
      d[3] = sub;
      if (n <= 4 && n > 0) {
        d[0] = static_cast<std::uint8_t>(0x43 | ((4 - n) << 2));
        std::memcpy(d + 4, buffer_, n);
        mode_ = Mode::kIdle;
      } else {
        d[0] = 0x41;
        putU32(d + 4, static_cast<std::uint32_t>(n));
        mode_ = Mode::kUploading;
        index_ = index;
        sub_ = sub;
        size_ = n;
        offset_ = 0;
        toggle_ = false;
      }
      respond(d, sink);
      return true;
    }
    case 3: {  // upload segment
      if (mode_ != Mode::kUploading) return abort(index_, sub_, sdo_abort::kInvalidCommand, sink), true;
      if (((cs & 0x10) != 0) != toggle_) return abort(index_, sub_, sdo_abort::kToggleBit, sink), true;
      const std::size_t n = size_ - offset_ < 7 ? size_ - offset_ : 7;
      const bool last = offset_ + n == size_;
      d[0] = static_cast<std::uint8_t>((toggle_ ? 0x10 : 0) | ((7 - n) << 1) | (last ? 1 : 0));
      std::memcpy(d + 1, buffer_ + offset_, n);
      offset_ += n;
      toggle_ = !toggle_;
      if (last) mode_ = Mode::kIdle;
      respond(d, sink);
      return true;
    }
    case 1: {  // initiate download
      d[0] = 0x60;
      d[1] = f.data[1];
      d[2] = f.data[2];
      d[3] = sub;
      if (cs & 0x02) {  // expedited
        const std::size_t n = (cs & 0x01) ? 4u - ((cs >> 2) & 0x3u) : 4u;
        const std::uint32_t code = od_.write(index, sub, f.data + 4, n);
        if (code != 0) return abort(index, sub, code, sink), true;
        if (keep_ && index == kept_index_ && sub == kept_sub_) od_.set(index, sub, kept_value_);
        mode_ = Mode::kIdle;
      } else {
        if (!od_.exists(index, sub)) {
          return abort(index, sub, od_.indexExists(index) ? sdo_abort::kNoSubIndex : sdo_abort::kNoObject, sink), true;
        }
        expected_ = (cs & 0x01) ? getU32(f.data + 4) : 0;
        if (expected_ > kMaxBytes) return abort(index, sub, sdo_abort::kOutOfMemory, sink), true;
        mode_ = Mode::kDownloading;
        index_ = index;
        sub_ = sub;
        size_ = 0;
        toggle_ = false;
      }
      respond(d, sink);
      return true;
    }
    case 0: {  // download segment
      if (mode_ != Mode::kDownloading) return abort(index_, sub_, sdo_abort::kInvalidCommand, sink), true;
      if (((cs & 0x10) != 0) != toggle_) return abort(index_, sub_, sdo_abort::kToggleBit, sink), true;
      const std::size_t n = 7u - ((cs >> 1) & 0x7u);
      if (size_ + n > kMaxBytes) return abort(index_, sub_, sdo_abort::kOutOfMemory, sink), true;
      std::memcpy(buffer_ + size_, f.data + 1, n);
      size_ += n;
      d[0] = static_cast<std::uint8_t>(0x20 | (toggle_ ? 0x10 : 0));
      toggle_ = !toggle_;
      if (cs & 0x01) {
        if (expected_ != 0 && size_ != expected_) return abort(index_, sub_, sdo_abort::kLengthMismatch, sink), true;
        const std::uint32_t code = od_.write(index_, sub_, buffer_, size_);
        if (code != 0) return abort(index_, sub_, code, sink), true;
        if (keep_ && index_ == kept_index_ && sub_ == kept_sub_) od_.set(index_, sub_, kept_value_);
        mode_ = Mode::kIdle;
      }
      respond(d, sink);
      return true;
    }
    default:
      abort(index, sub, sdo_abort::kInvalidCommand, sink);
      return true;
  }
}

}  // namespace can
}  // namespace active_yoke
