// The video flags every scenario takes: --video FILE, --video-fps, --video-size WxH,
// --video-slowdown X, --video-start, --video-end, --video-view axial|iso, --video-parts LIST,
// --snapshot FILE.png, --snapshot-time S.
#pragma once

#include <CLI/CLI.hpp>

#include "video.h"

namespace shearer::viz {

/// Registers the video flags on `app`, writing into `o` (which must outlive parsing). The
/// flags start from o's current values as defaults.
void addVideoFlags(CLI::App& app, VideoOptions& o);

}  // namespace shearer::viz
