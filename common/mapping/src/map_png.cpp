#include "sensornet/mapping/map_png.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <string>
#include <string_view>

#include "sensornet/io/atomic_file.hpp"

namespace sensornet::mapping {
namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
  throw MapFileError(file.string() + ": " + what);
}

class OpenCvCodec final : public ImageCodec {
 public:
  GreyImage read(const std::filesystem::path& file) const override {
    const cv::Mat mat = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
    if (mat.empty()) fail(file, "cannot decode image");
    if (mat.depth() != CV_8U) fail(file, "image is not 8 bits per channel");
    const int channels = mat.channels();
    if (channels != 1 && channels != 3 && channels != 4) {
      fail(file, "image has " + std::to_string(channels) + " channels (expected 1, 3 or 4)");
    }
    GreyImage img;
    img.width = mat.cols;
    img.height = mat.rows;
    const auto n = static_cast<std::size_t>(mat.cols) * static_cast<std::size_t>(mat.rows);
    img.grey.resize(n);
    img.alpha.assign(n, 255);
    std::size_t k = 0;
    for (int r = 0; r < mat.rows; ++r) {
      const uint8_t* row = mat.ptr<uint8_t>(r);
      for (int c = 0; c < mat.cols; ++c, ++k) {
        const uint8_t* px = row + static_cast<std::ptrdiff_t>(c) * channels;
        if (channels == 1) {
          img.grey[k] = px[0];
        } else {
          const int sum = px[0] + px[1] + px[2];
          img.grey[k] = static_cast<uint8_t>((sum + 1) / 3);  // rounded mean
          if (channels == 4) img.alpha[k] = px[3];
        }
      }
    }
    return img;
  }

  void write_png(const std::filesystem::path& file, int width, int height,
                 const std::vector<uint8_t>& pixels) const override {
    // imencode does not write through the Mat: the const_cast only satisfies its constructor.
    const cv::Mat mat(height, width, CV_8UC1, const_cast<uint8_t*>(pixels.data()));
    // Encoded in memory, then written whole (sensornet/io/atomic_file.hpp).
    std::vector<uint8_t> png;
    bool ok = false;
    try {
      ok = cv::imencode(".png", mat, png);
    } catch (const cv::Exception& e) {
      fail(file, std::string("cannot encode PNG: ") + e.what());
    }
    if (!ok) fail(file, "cannot encode PNG");
    try {
      io::write_file(file, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
    } catch (const io::FileError& e) {
      throw MapFileError(e.what());
    }
  }
};

}  // namespace

const ImageCodec& opencv_image_codec() {
  static const OpenCvCodec codec;
  return codec;
}

}  // namespace sensornet::mapping
