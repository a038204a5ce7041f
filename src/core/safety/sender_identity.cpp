#include "active_yoke/core/safety/sender_identity.h"

#include <utility>

namespace active_yoke {

SenderIdentity::SenderIdentity(std::string allowed, std::string own_process)
    : allowed_(std::move(allowed)), own_process_(std::move(own_process)), allowed_id_(senderId(allowed_)) {}

bool SenderIdentity::accepts(const std::string& publisher, std::uint32_t sender) const {
  if (allowed_.empty()) return true;
  if (sender != allowed_id_) return false;
  return publisher == allowed_ || publisher == own_process_;
}

}  // namespace active_yoke
