// Image writer: a resolved frame to a file through OpenImageIO, the format chosen by the extension
// (.png/.jpg/.tga/.tif: 8-bit; .exr: half float, linear). Written to a temporary file beside the
// target and renamed over it only on success, so a failed render never leaves a half-written file
// or truncates an existing one.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/resolve.h"

namespace knurl {

bool IsFloatImagePath(const std::string& path);  // .exr

// Checks the path's extension and that its folder is writable, before any rendering work.
// Throws std::runtime_error with a one-line message otherwise.
void CheckWritableImagePath(const std::string& path);

// Writes an RGBA8 or RGBA float (4 channels) image atomically. Throws std::runtime_error.
void WriteImageRgba8(const std::string& path, int width, int height, std::span<const uint8_t> rgba);
void WriteImageRgbaFloat(const std::string& path, int width, int height, const std::vector<float>& rgba);

// Resolves `frame` as the extension asks (8-bit with `encoding`, or float) and writes it.
void WriteFrame(const std::string& path, const FrameBuffer& frame, Encoding8 encoding);

}  // namespace knurl
