// The web viewer's static files (web/index.html, web/viewer.js, web/viewer.css),
// embedded into the binary at build time by server/CMakeLists.txt (viewer_assets.cc), so `serve`
// needs no source tree. ViewerAsset(name) is the file's text, "" for other names.
#pragma once

#include <string>

namespace plantshadow {

const std::string& ViewerAsset(const std::string& name);

}  // namespace plantshadow
