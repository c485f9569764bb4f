#pragma once
// cylacc-render's command line: its option table and the RenderRequest it describes, one
// definition for the tool (runtime/tools/cylacc_render.cpp) and for the Python module's render(),
// which passes its keyword arguments through the same table so that both accept the same options
// with the same checks and messages.
#include <cstdint>
#include <string>
#include <utility>

#include "format/common/command_line.h"
#include "runtime/render/render_job.h"

namespace cylacc {

inline constexpr RenderDevice kDevices[] = {RenderDevice::gpu, RenderDevice::cpu};
constexpr const char* device_name(RenderDevice device) { return device == RenderDevice::cpu ? "cpu" : "gpu"; }

const ToolSpec& render_tool_spec();

// The request the one-render options describe (--sweep's options are the tool's); with
// --frame A-B its frame is A.
RenderRequest make_render_request(const ParsedArgs& args);

// --frame's "K" or "A-B" (A <= B): the frames to render, else InputError naming --frame.
std::pair<std::uint32_t, std::uint32_t> parse_frames(const std::string& text);

}  // namespace cylacc
