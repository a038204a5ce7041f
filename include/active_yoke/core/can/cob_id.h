// CiA 301 predefined connection set: 11-bit COB-IDs from a function code and a node ID (1..127).
#pragma once

#include <cstdint>

namespace active_yoke {
namespace can {

constexpr std::uint32_t kNmtCobId = 0x000;
constexpr std::uint32_t kSyncCobId = 0x080;
constexpr std::uint32_t kEmcyBase = 0x080;
constexpr std::uint32_t kTimeCobId = 0x100;
constexpr std::uint32_t kSdoResponseBase = 0x580;  // server -> client
constexpr std::uint32_t kSdoRequestBase = 0x600;   // client -> server
constexpr std::uint32_t kHeartbeatBase = 0x700;

constexpr bool validNodeId(unsigned node_id) { return node_id >= 1 && node_id <= 127; }

constexpr std::uint32_t emcyCobId(std::uint8_t node_id) { return kEmcyBase + node_id; }
// TPDO n = 1..4 (device -> master): 0x180, 0x280, 0x380, 0x480 + node.
constexpr std::uint32_t tpdoCobId(unsigned n, std::uint8_t node_id) { return 0x080 + 0x100 * n + node_id; }
// RPDO n = 1..4 (master -> device): 0x200, 0x300, 0x400, 0x500 + node.
constexpr std::uint32_t rpdoCobId(unsigned n, std::uint8_t node_id) { return 0x100 + 0x100 * n + node_id; }
constexpr std::uint32_t sdoRequestCobId(std::uint8_t node_id) { return kSdoRequestBase + node_id; }
constexpr std::uint32_t sdoResponseCobId(std::uint8_t node_id) { return kSdoResponseBase + node_id; }
constexpr std::uint32_t heartbeatCobId(std::uint8_t node_id) { return kHeartbeatBase + node_id; }

// The function code (upper 4 of the 11 bits) and the node ID (lower 7) of a predefined COB-ID.
constexpr std::uint32_t functionCode(std::uint32_t cob_id) { return cob_id & 0x780; }
constexpr std::uint8_t nodeIdOf(std::uint32_t cob_id) { return static_cast<std::uint8_t>(cob_id & 0x7F); }

// The service a standard 11-bit COB-ID belongs to in the predefined connection set, for dispatch and for
// counting frames nobody expects ("unknown COB-ID").
enum class CobService { kNmt, kSync, kEmcy, kTime, kTpdo, kRpdo, kSdoResponse, kSdoRequest, kHeartbeat, kLss, kOther };

constexpr CobService cobService(std::uint32_t cob_id) {
  if (cob_id == kNmtCobId) return CobService::kNmt;
  if (cob_id == kSyncCobId) return CobService::kSync;
  if (cob_id == kTimeCobId) return CobService::kTime;
  if (cob_id == 0x7E4 || cob_id == 0x7E5) return CobService::kLss;
  if (cob_id > 0x7FF || !validNodeId(nodeIdOf(cob_id))) return CobService::kOther;
  switch (functionCode(cob_id)) {
    case 0x080: return CobService::kEmcy;
    case 0x180: case 0x280: case 0x380: case 0x480: return CobService::kTpdo;
    case 0x200: case 0x300: case 0x400: case 0x500: return CobService::kRpdo;
    case kSdoResponseBase: return CobService::kSdoResponse;
    case kSdoRequestBase: return CobService::kSdoRequest;
    case kHeartbeatBase: return CobService::kHeartbeat;
    default: return CobService::kOther;
  }
}

}  // namespace can
}  // namespace active_yoke
