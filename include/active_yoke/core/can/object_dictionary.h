// A small CANopen object dictionary for the virtual devices: entries by (index, sub-index) with a size, an
// access type and a value (integers up to 4 bytes, or a byte string for larger objects such as 0x1008).
// Built at start-up; reads and writes do not allocate for integer objects.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace active_yoke {
namespace can {

enum class OdAccess { kReadOnly, kReadWrite, kWriteOnly, kConst };

class ObjectDictionary {
 public:
  // Adds an integer object of `size` 1, 2 or 4 bytes. Throws std::invalid_argument for a duplicate or a size.
  void addInteger(std::uint16_t index, std::uint8_t sub, std::size_t size, OdAccess access, std::uint32_t value);
  // Adds a byte-string object (VISIBLE_STRING / DOMAIN), transferred segmented when longer than 4 bytes.
  void addString(std::uint16_t index, std::uint8_t sub, OdAccess access, const std::string& value,
                 std::size_t max_size = 64);

  bool exists(std::uint16_t index, std::uint8_t sub) const { return find(index, sub) >= 0; }
  bool indexExists(std::uint16_t index) const;

  // SDO access: 0 on success, else the CiA 301 abort code (object / sub-index missing, access, length).
  std::uint32_t read(std::uint16_t index, std::uint8_t sub, std::uint8_t* out, std::size_t capacity,
                     std::size_t& size) const;
  std::uint32_t write(std::uint16_t index, std::uint8_t sub, const std::uint8_t* data, std::size_t size);

  // Device-internal access (no access check; the entry must exist, else 0 / ignored).
  std::uint32_t get(std::uint16_t index, std::uint8_t sub = 0) const;
  void set(std::uint16_t index, std::uint8_t sub, std::uint32_t value);
  std::string getString(std::uint16_t index, std::uint8_t sub = 0) const;
  // Counts SDO writes (any object); lets a device notice configuration changes.
  std::uint64_t writes() const { return writes_; }

 private:
  struct Entry {
    std::uint16_t index;
    std::uint8_t sub;
    std::size_t size;      // integers: 1, 2 or 4; strings: current length
    std::size_t max_size;  // strings: capacity
    bool is_string;
    OdAccess access;
    std::uint32_t value;
    std::vector<std::uint8_t> bytes;
  };
  int find(std::uint16_t index, std::uint8_t sub) const;
  std::vector<Entry> entries_;
  std::uint64_t writes_ = 0;
};

}  // namespace can
}  // namespace active_yoke
