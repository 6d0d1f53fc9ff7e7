#pragma once
// What the fuzz targets share: a reader turning the fuzz bytes into values (a small
// FuzzedDataProvider of our own, so the regression build needs no clang header), and a scratch
// file for the readers that take a path.

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <span>
#include <string>
#include <system_error>
#include <type_traits>
#include <vector>

namespace sensornet::fuzz {

// Values from the front of the input; once it is used up every value is 0 (or the low end of
// its range), so any input decodes to something.
class Bytes {
 public:
  Bytes(const uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::size_t remaining() const { return pos_ < size_ ? size_ - pos_ : 0; }
  bool empty() const { return pos_ >= size_; }

  uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  template <class T>
  T integral() {
    static_assert(std::is_integral_v<T>);
    std::make_unsigned_t<T> v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i)
      v = static_cast<std::make_unsigned_t<T>>((v << 8) | byte());
    return static_cast<T>(v);
  }
  // In [lo, hi].
  template <class T>
  T in_range(T lo, T hi) {
    static_assert(std::is_integral_v<T>);
    const uint64_t span = static_cast<uint64_t>(hi) - static_cast<uint64_t>(lo);
    const uint64_t raw = span < 256     ? byte()
                         : span < 65536 ? integral<uint16_t>()
                                        : integral<uint32_t>();
    return static_cast<T>(static_cast<uint64_t>(lo) +
                          (span == UINT64_MAX ? raw : raw % (span + 1)));
  }
  bool boolean() { return (byte() & 1) != 0; }
  // One of the corner values (NaN, infinities, huge, tiny, negative, zero) or one in [lo, hi].
  double number(double lo, double hi) {
    const uint8_t kind = byte();
    switch (kind % 16) {
      case 0: return std::numeric_limits<double>::quiet_NaN();
      case 1: return std::numeric_limits<double>::infinity();
      case 2: return -std::numeric_limits<double>::infinity();
      case 3: return std::numeric_limits<double>::max();
      case 4: return -std::numeric_limits<double>::max();
      case 5: return std::numeric_limits<double>::denorm_min();
      case 6: return 0.0;
      case 7: return -1e9;
      case 8: return 1e9;
      case 9: {  // any bit pattern
        const auto bits = integral<uint64_t>();
        double v;
        std::memcpy(&v, &bits, sizeof v);
        return v;
      }
      default: return lo + (hi - lo) * static_cast<double>(integral<uint16_t>()) / 65535.0;
    }
  }
  float number_f(float lo, float hi) { return static_cast<float>(number(lo, hi)); }
  // Up to `max` characters, mostly from `alphabet` (empty: any byte).
  std::string text(std::size_t max, const std::string& alphabet = "") {
    const std::size_t n = in_range<std::size_t>(0, max);
    std::string s;
    for (std::size_t i = 0; i < n; ++i) {
      const uint8_t b = byte();
      s.push_back(alphabet.empty() ? static_cast<char>(b) : alphabet[b % alphabet.size()]);
    }
    return s;
  }
  // The next `n` bytes (fewer at the end).
  std::span<const uint8_t> take(std::size_t n) {
    const std::size_t k = std::min(n, remaining());
    const std::span<const uint8_t> out(data_ + pos_, k);
    pos_ += k;
    return out;
  }
  // The rest of the input.
  std::span<const uint8_t> rest() { return take(remaining()); }

 private:
  const uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

// A folder of this process's own under the temp folder, removed at exit.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : dir_(std::filesystem::temp_directory_path() /
             ("sensornet-fuzz-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(dir_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  // Writes `bytes` to `file` in the folder; returns its path.
  std::filesystem::path write(const std::string& file, std::span<const uint8_t> bytes) const {
    const std::filesystem::path p = dir_ / file;
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    return p;
  }
  const std::filesystem::path& path() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

}  // namespace sensornet::fuzz
