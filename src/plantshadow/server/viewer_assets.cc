#include "plantshadow/server/viewer_assets.h"

#include <map>
#include <utility>
#include <vector>

namespace plantshadow {
namespace internal {
// web/* embedded by server/CMakeLists.txt (plantshadow_embed_files).
const std::vector<std::pair<std::string, std::string>>& EmbeddedViewerAssets();
}  // namespace internal

const std::string& ViewerAsset(const std::string& name) {
  static const std::map<std::string, std::string> assets(internal::EmbeddedViewerAssets().begin(),
                                                         internal::EmbeddedViewerAssets().end());
  static const std::string none;
  const auto it = assets.find(name);
  return it == assets.end() ? none : it->second;
}

}  // namespace plantshadow
