// The page's files (web/), embedded at build time by embed_web.cmake so that dp-station is one
// file to install and serves nothing from the disk.
#pragma once

#include <cstddef>
#include <string_view>

namespace dp::station {

struct WebAsset {
  std::string_view path;  ///< "/", "/station.js", ...
  std::string_view mime;
  std::string_view body;
};

/// The asset served at `path`, or nullptr. O(assets).
[[nodiscard]] const WebAsset* find_web_asset(std::string_view path) noexcept;

}  // namespace dp::station
