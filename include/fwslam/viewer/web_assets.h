#pragma once
// The viewer's page (src/viewer/web/) and three.js (Thirdparty/threejs/),
// embedded in the binary when it is built (src/viewer/CMakeLists.txt), so
// mono_fw serves them from wherever it runs, the build folder or an install.

#include <string_view>
#include <vector>

namespace fwslam {

struct WebAsset {
  std::string_view path;          ///< URL path, e.g. "/index.html".
  std::string_view content_type;  ///< HTTP Content-Type.
  std::string_view bytes;
};

/// Every embedded file, "/" first (the page).
const std::vector<WebAsset>& WebAssets();

}  // namespace fwslam
