// The console's static files served over HTTP from the bridge's port: an HTTP request resource mapped to a file
// under one root directory, never outside it (no "..", no absolute escape), with its content type.
#pragma once

#include <string>

namespace active_yoke {
namespace bridge {

struct StaticFile {
  bool ok = false;
  int status = 404;  // 200, 400 (a bad path), 404
  std::string path;  // root + the resource's path ("/" -> "/index.html")
  std::string content_type;
};

// `resource` as in the request line ("/app.js?x=1"): the query and fragment are ignored, %XX decoded. A path
// with a ".." segment, a NUL or a backslash is refused with 400. Does not look at the file system.
StaticFile resolveStaticFile(const std::string& root, const std::string& resource);

// "text/html; charset=utf-8" for .html, and so on; "application/octet-stream" for the unknown.
std::string contentTypeFor(const std::string& path);

}  // namespace bridge
}  // namespace active_yoke
