#pragma once
// An image's size from its header, read before the image is decoded: a small file can hold a
// huge image (a 2.8 MB PNG of 25000 x 25000 pixels decodes to 625 MB per channel), and the
// readers refuse one above their pixel limit before any decoder allocates. Knows the formats
// semex reads images in: PNG, PBM/PGM/PPM, BMP, JPEG and TIFF.

#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "semex/base/error.hpp"
#include "semex/base/limits.hpp"
#include "semex/base/text_file.hpp"

namespace semex {

struct ImageSize {
  std::uint64_t width = 0, height = 0;
  std::uint64_t Pixels() const { return width * height; }
};

namespace image_size_detail {

inline std::uint32_t Be16(const unsigned char* p) { return (std::uint32_t{p[0]} << 8) | p[1]; }
inline std::uint32_t Be32(const unsigned char* p) { return (Be16(p) << 16) | Be16(p + 2); }
inline std::uint32_t Le16(const unsigned char* p) { return (std::uint32_t{p[1]} << 8) | p[0]; }
inline std::uint32_t Le32(const unsigned char* p) { return (Le16(p + 2) << 16) | Le16(p); }

// PBM/PGM/PPM (P1-P6): "P5 <w> <h> ..." with '#' comments between the fields.
inline std::optional<ImageSize> Pnm(const std::vector<unsigned char>& b) {
  size_t i = 2;
  std::uint64_t v[2] = {0, 0};
  for (std::uint64_t& x : v) {
    while (i < b.size()) {
      if (b[i] == '#') {
        while (i < b.size() && b[i] != '\n') ++i;
      } else if (b[i] == ' ' || b[i] == '\t' || b[i] == '\r' || b[i] == '\n') {
        ++i;
      } else {
        break;
      }
    }
    if (i >= b.size() || b[i] < '0' || b[i] > '9') return std::nullopt;
    while (i < b.size() && b[i] >= '0' && b[i] <= '9' && x < (1ull << 40)) x = 10 * x + (b[i++] - '0');
  }
  return ImageSize{v[0], v[1]};
}

// JPEG: the first start-of-frame marker (SOF0-SOF15 but DHT C4, JPG C8, DAC CC) holds the size.
inline std::optional<ImageSize> Jpeg(std::ifstream& in) {
  in.seekg(2);
  unsigned char m[2];
  while (in.read(reinterpret_cast<char*>(m), 2)) {
    if (m[0] != 0xFF) return std::nullopt;
    if (m[1] == 0xFF) {  // fill byte
      in.seekg(-1, std::ios::cur);
      continue;
    }
    if (m[1] == 0xD8 || m[1] == 0x01 || (m[1] >= 0xD0 && m[1] <= 0xD7)) continue;  // no length
    unsigned char len[2];
    if (!in.read(reinterpret_cast<char*>(len), 2)) return std::nullopt;
    const std::uint32_t n = Be16(len);
    if (n < 2) return std::nullopt;
    if (m[1] >= 0xC0 && m[1] <= 0xCF && m[1] != 0xC4 && m[1] != 0xC8 && m[1] != 0xCC) {
      unsigned char f[5];
      if (!in.read(reinterpret_cast<char*>(f), 5)) return std::nullopt;
      return ImageSize{Be16(f + 3), Be16(f + 1)};
    }
    in.seekg(n - 2, std::ios::cur);
  }
  return std::nullopt;
}

// TIFF: tags 256 (ImageWidth) and 257 (ImageLength) of the first image file directory.
inline std::optional<ImageSize> Tiff(std::ifstream& in, bool little) {
  auto u16 = [&](const unsigned char* p) { return little ? Le16(p) : Be16(p); };
  auto u32 = [&](const unsigned char* p) { return little ? Le32(p) : Be32(p); };
  unsigned char h[8];
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(h), 8)) return std::nullopt;
  in.seekg(u32(h + 4));
  unsigned char c[2];
  if (!in.read(reinterpret_cast<char*>(c), 2)) return std::nullopt;
  const std::uint32_t entries = u16(c);
  ImageSize s;
  for (std::uint32_t k = 0; k < entries && k < 4096; ++k) {
    unsigned char e[12];
    if (!in.read(reinterpret_cast<char*>(e), 12)) return std::nullopt;
    const std::uint32_t tag = u16(e), type = u16(e + 2);
    const std::uint64_t value = type == 3 ? u16(e + 8) : u32(e + 8);
    if (tag == 256) s.width = value;
    if (tag == 257) s.height = value;
  }
  if (s.width == 0 || s.height == 0) return std::nullopt;
  return s;
}

}  // namespace image_size_detail

/// The width and height an image file's header declares; throws semex::Error naming the file
/// when it cannot be read or is in none of the formats above.
inline ImageSize ReadImageSize(const std::string& path) {
  namespace d = image_size_detail;
  CheckReadableFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "", "cannot open image");
  std::vector<unsigned char> b(512, 0);
  in.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(b.size()));
  b.resize(static_cast<size_t>(in.gcount()));
  in.clear();
  std::optional<ImageSize> s;
  const auto starts = [&](std::initializer_list<unsigned char> sig) {
    if (b.size() < sig.size()) return false;
    size_t i = 0;
    for (const unsigned char c : sig) {
      if (b[i++] != c) return false;
    }
    return true;
  };
  if (starts({0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'})) {
    if (b.size() >= 24 && b[12] == 'I' && b[13] == 'H' && b[14] == 'D' && b[15] == 'R') s = ImageSize{d::Be32(&b[16]), d::Be32(&b[20])};
  } else if (b.size() >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6') {
    s = d::Pnm(b);
  } else if (starts({'B', 'M'})) {
    if (b.size() >= 26) {
      const std::uint32_t header = d::Le32(&b[14]);
      if (header == 12) {
        s = ImageSize{d::Le16(&b[18]), d::Le16(&b[20])};
      } else {
        const auto h = static_cast<std::int32_t>(d::Le32(&b[22]));
        const std::uint64_t hh = h < 0 ? static_cast<std::uint64_t>(-static_cast<std::int64_t>(h)) : static_cast<std::uint64_t>(h);
        s = ImageSize{static_cast<std::uint64_t>(static_cast<std::int32_t>(d::Le32(&b[18])) < 0 ? 0 : d::Le32(&b[18])), hh};
      }
    }
  } else if (starts({0xFF, 0xD8})) {
    s = d::Jpeg(in);
  } else if (starts({'I', 'I', 42, 0}) || starts({'M', 'M', 0, 42})) {
    s = d::Tiff(in, b[0] == 'I');
  } else {
    throw Error(path, "", "not an image semex reads (PNG, PGM/PPM/PBM, BMP, JPEG or TIFF)");
  }
  if (!s || s->width == 0 || s->height == 0) throw Error(path, "", "corrupt image header (no size)");
  return *s;
}

/// Throws semex::Error naming `source` and `field` when image `path` of size `s` has more
/// than `limits.max_image_pixels` pixels.
inline void CheckImageSize(const ImageSize& s, const std::string& path, const InputLimits& limits, const std::string& source,
                           const std::string& field) {
  if (static_cast<double>(s.width) * static_cast<double>(s.height) > limits.max_image_pixels) {
    throw Error(source, field,
                "image '" + path + "' is " + std::to_string(s.width) + " x " + std::to_string(s.height) + " pixels, above " +
                    LimitName("max_image_pixels", limits.max_image_pixels));
  }
}
/// The same for the image at `path`, whose header is read; returns its size.
inline ImageSize CheckImageSize(const std::string& path, const InputLimits& limits, const std::string& source,
                                const std::string& field) {
  const ImageSize s = ReadImageSize(path);
  CheckImageSize(s, path, limits, source, field);
  return s;
}

}  // namespace semex
