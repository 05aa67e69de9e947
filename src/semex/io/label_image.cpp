// Segmentation label images: 16-bit labels, colour pictures, the ipa ground-truth drawings.

#include "semex/io/label_image.hpp"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "semex/base/error.hpp"
#include "semex/base/image_size.hpp"
#include "semex/io/files.hpp"

namespace semex::io {
namespace {

constexpr int kIpaFreeAbove = 250;  // ipa_room_segmentation's threshold of its drawings

bool IsGrey(const cv::Vec3b& c) { return c[0] == c[1] && c[1] == c[2]; }

// 8-bit colour (BGR) or grey pixels as labels: colours when some pixel is not grey.
LabelImage FromEightBit(const cv::Mat& img) {
  LabelImage out{img.cols, img.rows, std::vector<int>(img.total(), 0), LabelConvention::kIpaGroundTruth};
  cv::Mat bgr = img;  // alpha is ignored
  if (img.channels() == 4) cv::cvtColor(img, bgr, cv::COLOR_BGRA2BGR);
  if (img.channels() == 2) cv::extractChannel(img, bgr, 0);
  bool colour = false;
  if (bgr.channels() == 3) {
    for (int r = 0; r < bgr.rows && !colour; ++r) {
      for (int c = 0; c < bgr.cols && !colour; ++c) colour = !IsGrey(bgr.at<cv::Vec3b>(r, c));
    }
  }
  if (colour) {
    out.convention = LabelConvention::kColours;
    for (int r = 0; r < bgr.rows; ++r) {
      for (int c = 0; c < bgr.cols; ++c) {
        const cv::Vec3b& p = bgr.at<cv::Vec3b>(r, c);
        if (!IsGrey(p)) out.labels[static_cast<size_t>(r) * static_cast<size_t>(bgr.cols) + static_cast<size_t>(c)] = (p[2] << 16) | (p[1] << 8) | p[0];
      }
    }
    return out;
  }
  cv::Mat grey;
  if (bgr.channels() == 1) {
    grey = bgr;
  } else {
    cv::extractChannel(bgr, grey, 0);  // all channels equal
  }
  const cv::Mat free = grey > kIpaFreeAbove;
  cv::Mat components;
  cv::connectedComponents(free, components, 8, CV_32S);
  for (int r = 0; r < components.rows; ++r) {
    for (int c = 0; c < components.cols; ++c) out.labels[static_cast<size_t>(r) * static_cast<size_t>(components.cols) + static_cast<size_t>(c)] = components.at<int>(r, c);
  }
  return out;
}

// A colour of label `label`: hues a golden angle apart, three brightness levels, never grey.
cv::Vec3b LabelColour(int label) {
  const double hue = std::fmod(label * 137.50776, 360.0);
  const double value = 0.95 - 0.2 * (label / 7 % 3);
  const double sat = 0.75;
  const double c = value * sat, x = c * (1 - std::fabs(std::fmod(hue / 60.0, 2.0) - 1)), m = value - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(hue / 60.0) % 6) {
    case 0: r = c, g = x; break;
    case 1: r = x, g = c; break;
    case 2: g = c, b = x; break;
    case 3: g = x, b = c; break;
    case 4: r = x, b = c; break;
    default: r = c, b = x; break;
  }
  const auto u8 = [&](double v) { return static_cast<unsigned char>(std::lround(255.0 * (v + m))); };
  cv::Vec3b out(u8(b), u8(g), u8(r));
  if (IsGrey(out)) out[0] = static_cast<unsigned char>(out[0] ^ 0x40);
  return out;
}

void CheckSize(const LabelImage& image, const char* what) {
  if (image.width <= 0 || image.height <= 0 ||
      image.labels.size() != static_cast<size_t>(image.width) * static_cast<size_t>(image.height)) {
    throw std::invalid_argument(std::string(what) + ": labels do not fill a " + std::to_string(image.width) + " x " +
                                std::to_string(image.height) + " image");
  }
}

void WriteEncoded(const std::string& path, const cv::Mat& img) {
  std::vector<std::uint8_t> buf;
  if (!cv::imencode(".png", img, buf)) throw Error(path, "", "cannot encode the PNG");
  WriteFileAtomic(path, std::string(buf.begin(), buf.end()));
}

}  // namespace

const char* LabelConventionName(LabelConvention c) {
  switch (c) {
    case LabelConvention::kLabels16: return "labels16";
    case LabelConvention::kColours: return "colours";
    case LabelConvention::kIpaGroundTruth: return "ipa-gt";
  }
  return "?";
}

LabelImage ReadLabelImage(const std::string& path, const InputLimits& limits) {
  CheckImageSize(path, limits, path, "");  // names the file when missing or not an image
  cv::Mat img;
  try {
    img = cv::imread(path, cv::IMREAD_UNCHANGED | cv::IMREAD_ANYDEPTH);
  } catch (const cv::Exception& e) {
    throw Error(path, "", std::string("cannot decode image: ") + e.what());
  }
  if (img.empty()) throw Error(path, "", "cannot decode image (empty, truncated or not an image)");
  if (img.depth() == CV_16U) {
    if (img.channels() != 1) throw Error(path, "", "a 16-bit label image must be grey (one channel), not " + std::to_string(img.channels()) + " channels");
    LabelImage out{img.cols, img.rows, std::vector<int>(img.total(), 0), LabelConvention::kLabels16};
    for (int r = 0; r < img.rows; ++r) {
      for (int c = 0; c < img.cols; ++c) out.labels[static_cast<size_t>(r) * static_cast<size_t>(img.cols) + static_cast<size_t>(c)] = img.at<std::uint16_t>(r, c);
    }
    return out;
  }
  if (img.depth() != CV_8U) throw Error(path, "", "pixels must be 8-bit (colours, ipa drawings) or 16-bit (labels)");
  return FromEightBit(img);
}

void WriteLabelImage(const std::string& path, const LabelImage& image) {
  CheckSize(image, "WriteLabelImage");
  cv::Mat img(image.height, image.width, CV_16UC1);
  for (int r = 0; r < image.height; ++r) {
    for (int c = 0; c < image.width; ++c) {
      const int l = image.labels[static_cast<size_t>(r) * static_cast<size_t>(image.width) + static_cast<size_t>(c)];
      if (l < 0 || l > 65535) throw std::invalid_argument("WriteLabelImage: label " + std::to_string(l) + " outside 0..65535");
      img.at<std::uint16_t>(r, c) = static_cast<std::uint16_t>(l);
    }
  }
  WriteEncoded(path, img);
}

void WriteLabelColourImage(const std::string& path, const LabelImage& image, const grid::OccupancyGrid* background) {
  CheckSize(image, "WriteLabelColourImage");
  if (background != nullptr && (background->width() != image.width || background->height() != image.height)) {
    throw std::invalid_argument("WriteLabelColourImage: the background grid's size differs from the image's");
  }
  cv::Mat img(image.height, image.width, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int r = 0; r < image.height; ++r) {
    for (int c = 0; c < image.width; ++c) {
      const int l = image.labels[static_cast<size_t>(r) * static_cast<size_t>(image.width) + static_cast<size_t>(c)];
      if (l != 0) {
        img.at<cv::Vec3b>(r, c) = LabelColour(l);
      } else if (background != nullptr) {
        const grid::Cell cell = background->at(c, image.height - 1 - r);
        const unsigned char v = cell == grid::Cell::kFree ? 255 : (cell == grid::Cell::kOccupied ? 0 : 160);
        img.at<cv::Vec3b>(r, c) = cv::Vec3b(v, v, v);
      }
    }
  }
  WriteEncoded(path, img);
}

LabelImage LabelImageFromGrid(const std::vector<int>& cell_labels, int width, int height) {
  LabelImage out{width, height, std::vector<int>(cell_labels.size(), 0), LabelConvention::kLabels16};
  CheckSize({width, height, cell_labels, LabelConvention::kLabels16}, "LabelImageFromGrid");
  for (int iy = 0; iy < height; ++iy) {
    const size_t row = static_cast<size_t>(height - 1 - iy) * static_cast<size_t>(width);
    for (int ix = 0; ix < width; ++ix) out.labels[row + static_cast<size_t>(ix)] = cell_labels[static_cast<size_t>(iy) * static_cast<size_t>(width) + static_cast<size_t>(ix)];
  }
  return out;
}

}  // namespace semex::io
