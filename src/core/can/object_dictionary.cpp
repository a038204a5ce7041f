#include "active_yoke/core/can/object_dictionary.h"

#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "active_yoke/core/can/sdo_abort.h"

namespace active_yoke {
namespace can {
namespace {

std::string where(std::uint16_t index, std::uint8_t sub) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%04X:%02X", index, sub);
  return buf;
}

}  // namespace

int ObjectDictionary::find(std::uint16_t index, std::uint8_t sub) const {
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].index == index && entries_[i].sub == sub) return static_cast<int>(i);
  }
  return -1;
}

bool ObjectDictionary::indexExists(std::uint16_t index) const {
  for (const Entry& e : entries_) {
    if (e.index == index) return true;
  }
  return false;
}

void ObjectDictionary::addInteger(std::uint16_t index, std::uint8_t sub, std::size_t size, OdAccess access,
                                  std::uint32_t value) {
  if (size != 1 && size != 2 && size != 4) {
    throw std::invalid_argument("object " + where(index, sub) + " size = " + std::to_string(size) +
                                ": allowed 1, 2 or 4 bytes");
  }
  if (exists(index, sub)) throw std::invalid_argument("object " + where(index, sub) + " defined twice");
  const std::uint32_t mask = size == 4 ? 0xFFFFFFFFu : (1u << (8 * size)) - 1u;
  entries_.push_back(Entry{index, sub, size, size, false, access, value & mask, {}});
}

void ObjectDictionary::addString(std::uint16_t index, std::uint8_t sub, OdAccess access, const std::string& value,
                                 std::size_t max_size) {
  if (exists(index, sub)) throw std::invalid_argument("object " + where(index, sub) + " defined twice");
  if (value.size() > max_size) {
    throw std::invalid_argument("object " + where(index, sub) + " value longer than its max_size");
  }
  Entry e{index, sub, value.size(), max_size, true, access, 0, std::vector<std::uint8_t>(value.begin(), value.end())};
  e.bytes.reserve(max_size);
  entries_.push_back(std::move(e));
}

std::uint32_t ObjectDictionary::read(std::uint16_t index, std::uint8_t sub, std::uint8_t* out, std::size_t capacity,
                                     std::size_t& size) const {
  const int i = find(index, sub);
  if (i < 0) return indexExists(index) ? sdo_abort::kNoSubIndex : sdo_abort::kNoObject;
  const Entry& e = entries_[static_cast<std::size_t>(i)];
  if (e.access == OdAccess::kWriteOnly) return sdo_abort::kWriteOnly;
  if (e.size > capacity) return sdo_abort::kOutOfMemory;
  size = e.size;
  if (e.is_string) {
    if (e.size > 0) std::memcpy(out, e.bytes.data(), e.size);
  } else {
    for (std::size_t b = 0; b < e.size; ++b) out[b] = static_cast<std::uint8_t>(e.value >> (8 * b));
  }
  return 0;
}

std::uint32_t ObjectDictionary::write(std::uint16_t index, std::uint8_t sub, const std::uint8_t* data,
                                      std::size_t size) {
  const int i = find(index, sub);
  if (i < 0) return indexExists(index) ? sdo_abort::kNoSubIndex : sdo_abort::kNoObject;
  Entry& e = entries_[static_cast<std::size_t>(i)];
  if (e.access == OdAccess::kReadOnly || e.access == OdAccess::kConst) return sdo_abort::kReadOnly;
  if (e.is_string) {
    if (size > e.max_size) return sdo_abort::kLengthTooHigh;
    e.bytes.assign(data, data + size);
    e.size = size;
  } else {
    if (size > e.size) return sdo_abort::kLengthTooHigh;
    if (size < e.size) return sdo_abort::kLengthTooLow;
    std::uint32_t v = 0;
    for (std::size_t b = 0; b < size; ++b) v |= static_cast<std::uint32_t>(data[b]) << (8 * b);
    e.value = v;
  }
  ++writes_;
  return 0;
}

std::uint32_t ObjectDictionary::get(std::uint16_t index, std::uint8_t sub) const {
  const int i = find(index, sub);
  return i < 0 ? 0 : entries_[static_cast<std::size_t>(i)].value;
}

void ObjectDictionary::set(std::uint16_t index, std::uint8_t sub, std::uint32_t value) {
  const int i = find(index, sub);
  if (i < 0) return;
  Entry& e = entries_[static_cast<std::size_t>(i)];
  e.value = e.size == 4 ? value : value & ((1u << (8 * e.size)) - 1u);
}

std::string ObjectDictionary::getString(std::uint16_t index, std::uint8_t sub) const {
  const int i = find(index, sub);
  if (i < 0) return "";
  const Entry& e = entries_[static_cast<std::size_t>(i)];
  return std::string(e.bytes.begin(), e.bytes.end());
}

}  // namespace can
}  // namespace active_yoke
