#include "rasterizer/image_writer.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

#include <OpenImageIO/imageio.h>

namespace knurl {
namespace {

namespace fs = std::filesystem;

std::string Extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

void WriteAtomically(const std::string& path, int width, int height, OIIO::TypeDesc format,
                     const void* pixels) {
  CheckWritableImagePath(path);
  // Same folder, so the rename is atomic; the extension is kept so OpenImageIO picks the format.
  const fs::path target(path);
  const fs::path temp = target.parent_path() /
                        (".knurl-tmp-" + std::to_string(::getpid()) + "-" + target.filename().string());
  auto out = OIIO::ImageOutput::create(temp.string());
  if (!out) throw std::runtime_error("cannot write '" + path + "': no writer for this format");
  OIIO::ImageSpec spec(width, height, 4, Extension(path) == ".exr" ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UINT8);
  spec.channelnames = {"R", "G", "B", "A"};
  spec.alpha_channel = 3;
  const bool ok = out->open(temp.string(), spec) && out->write_image(format, pixels) && out->close();
  if (!ok) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw std::runtime_error("cannot write '" + path + "': " + out->geterror());
  }
  std::error_code error;
  fs::rename(temp, target, error);
  if (error) {
    fs::remove(temp, error);
    throw std::runtime_error("cannot write '" + path + "': rename failed");
  }
}

}  // namespace

bool IsFloatImagePath(const std::string& path) { return Extension(path) == ".exr"; }

void CheckWritableImagePath(const std::string& path) {
  static const char* kKnown[] = {".png", ".jpg", ".jpeg", ".tga", ".tif", ".tiff", ".exr", ".bmp"};
  const std::string ext = Extension(path);
  if (std::find(std::begin(kKnown), std::end(kKnown), ext) == std::end(kKnown)) {
    throw std::runtime_error("output '" + path + "': unknown image extension '" + ext +
                             "' (use .png, .jpg, .tga, .tif or .exr)");
  }
  fs::path folder = fs::path(path).parent_path();
  if (folder.empty()) folder = ".";
  if (!fs::is_directory(folder) || ::access(folder.c_str(), W_OK) != 0) {
    throw std::runtime_error("output '" + path + "': folder '" + folder.string() +
                             "' does not exist or is not writable");
  }
  if (fs::is_directory(path)) throw std::runtime_error("output '" + path + "' is a folder");
}

void WriteImageRgba8(const std::string& path, int width, int height, std::span<const uint8_t> rgba) {
  WriteAtomically(path, width, height, OIIO::TypeDesc::UINT8, rgba.data());
}

void WriteImageRgbaFloat(const std::string& path, int width, int height, const std::vector<float>& rgba) {
  WriteAtomically(path, width, height, OIIO::TypeDesc::FLOAT, rgba.data());
}

void WriteFrame(const std::string& path, const FrameBuffer& frame, Encoding8 encoding) {
  if (IsFloatImagePath(path)) {
    WriteImageRgbaFloat(path, frame.Width(), frame.Height(), ResolveRgbaFloat(frame));
  } else {
    WriteImageRgba8(path, frame.Width(), frame.Height(), ResolveRgba8(frame, encoding));
  }
}

}  // namespace knurl
