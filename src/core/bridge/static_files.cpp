// Static files of the console: see include/active_yoke/core/bridge/static_files.h.
#include "active_yoke/core/bridge/static_files.h"

#include <map>

namespace active_yoke {
namespace bridge {

namespace {
int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
}  // namespace

std::string contentTypeFor(const std::string& path) {
  static const std::map<std::string, std::string> types{
      {".html", "text/html; charset=utf-8"}, {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"}, {".css", "text/css; charset=utf-8"},
      {".json", "application/json"}, {".png", "image/png"}, {".svg", "image/svg+xml"},
      {".ico", "image/x-icon"}, {".txt", "text/plain; charset=utf-8"}, {".map", "application/json"}};
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "application/octet-stream";
  auto it = types.find(path.substr(dot));
  return it == types.end() ? "application/octet-stream" : it->second;
}

StaticFile resolveStaticFile(const std::string& root, const std::string& resource) {
  StaticFile f;
  std::string raw = resource.substr(0, resource.find_first_of("?#"));
  std::string path;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] == '%') {
      if (i + 2 >= raw.size() || hexValue(raw[i + 1]) < 0 || hexValue(raw[i + 2]) < 0) {
        f.status = 400;
        return f;
      }
      path.push_back(static_cast<char>(hexValue(raw[i + 1]) * 16 + hexValue(raw[i + 2])));
      i += 2;
    } else {
      path.push_back(raw[i]);
    }
  }
  if (path.empty() || path[0] != '/' || path.find('\0') != std::string::npos ||
      path.find('\\') != std::string::npos) {
    f.status = 400;
    return f;
  }
  // Refuse any ".." segment (after decoding, so "%2e%2e" is caught too).
  std::size_t i = 0;
  while (i < path.size()) {
    std::size_t j = path.find('/', i + 1);
    if (j == std::string::npos) j = path.size();
    if (path.substr(i + 1, j - i - 1) == "..") {
      f.status = 400;
      return f;
    }
    i = j;
  }
  if (path.back() == '/') path += "index.html";
  f.ok = true;
  f.status = 200;
  f.path = root + path;
  f.content_type = contentTypeFor(f.path);
  return f;
}

}  // namespace bridge
}  // namespace active_yoke
