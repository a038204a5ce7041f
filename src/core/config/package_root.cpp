#include "active_yoke/core/config/package_root.h"

#include <filesystem>
#include <system_error>

namespace active_yoke {

namespace fs = std::filesystem;

std::optional<std::string> findPackageRoot(const std::string& start) {
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(start.empty() ? "." : start), ec);
  if (ec) return std::nullopt;
  if (!fs::is_directory(p, ec)) p = p.parent_path();
  for (;;) {
    if (fs::is_regular_file(p / "config" / "yoke.yaml", ec)) return p.lexically_normal().string();
    // An install space: <prefix>/lib/active_yoke/<program> finds <prefix>/share/active_yoke.
    const fs::path share = p / "share" / "active_yoke";
    if (fs::is_regular_file(share / "config" / "yoke.yaml", ec)) return share.lexically_normal().string();
    if (p == p.parent_path() || p.empty()) return std::nullopt;
    p = p.parent_path();
  }
}

std::optional<std::string> findPackageRootOfThisProgram() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return std::nullopt;
  return findPackageRoot(exe.parent_path().string());
}

}  // namespace active_yoke
