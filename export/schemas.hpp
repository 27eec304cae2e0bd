#pragma once
// The JSON schemas of the exported channels: Foxglove's where one fits (embedded from
// export/schemas/, see tools/mcap-check/vendor-schemas.mjs), wmsim's own for the rest.

#include <string_view>

namespace wmsim::mcap_export {

enum class FoxgloveSchema { scene_update, frame_transform, pose_in_frame, poses_in_frame };

// The schema's JSON text, as published in @foxglove/schemas.
std::string_view foxglove_schema(FoxgloveSchema s);

}  // namespace wmsim::mcap_export
