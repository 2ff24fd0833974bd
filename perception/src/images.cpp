#include "scenekb/perception/images.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string_view>
#include <system_error>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cv_images.h"
#include "image_header.h"
#include "scenekb/perception/errors.h"

namespace scenekb::perception {

namespace {

void check_regular_file(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw PerceptionError(path, "is not a regular file");
}

// A camera image has a few million pixels at most. Every format's header says its size
// before anything is decoded, so a small file that would inflate into gigabytes (OpenCV's
// own limit is 2^30 pixels) is refused first, and a format whose header is not read here is
// not read at all.
constexpr std::uint64_t kMostPixels = std::uint64_t{1} << 24;  // 4096 x 4096

// No image file of kMostPixels, 4 channels of 4 bytes, is larger than this.
constexpr std::uintmax_t kMostImageBytes = std::uintmax_t{1} << 28;

void check_declared_size(const std::string& path) {
  std::error_code ec;
  if (const std::uintmax_t size = std::filesystem::file_size(path, ec);
      !ec && size > kMostImageBytes)
    throw PerceptionError(path, std::to_string(size) + " bytes, more than an image of " +
                                    std::to_string(kMostPixels) + " pixels can take");
  std::ifstream in(path, std::ios::binary);
  // A header, with a JPEG's markers before its frame (EXIF thumbnails among them), fits in
  // the first 256 KB; a TIFF's first directory may be anywhere, so a TIFF is read whole
  // (within kMostImageBytes).
  std::string head(std::size_t{256} << 10, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.size() >= 4 && (head.compare(0, 4, std::string("II*\0", 4)) == 0 ||
                           head.compare(0, 4, std::string("MM\0*", 4)) == 0)) {
    std::ifstream whole(path, std::ios::binary);
    head.assign(std::istreambuf_iterator<char>(whole), {});
  }
  const detail::ImageHeaderRead r = detail::read_image_header(head);
  if (!r.header) throw PerceptionError(path, r.error);
  const std::uint64_t width = r.header->width, height = r.header->height;
  if (width == 0 || height == 0)
    throw PerceptionError(path, "a " + r.header->format + " of no size");
  if (width > kMostPixels || height > kMostPixels || width * height > kMostPixels)
    throw PerceptionError(path, "is " + std::to_string(width) + "x" + std::to_string(height) +
                                    ", more than the " + std::to_string(kMostPixels) +
                                    " pixels an image may have");
}

// OpenCV's errors (an image too large to decode, say) carry no file name: these do.
cv::Mat read_image(const std::string& path, int flags) {
  check_regular_file(path);
  check_declared_size(path);
  cv::Mat image;
  try {
    image = cv::imread(path, flags);
  } catch (const cv::Exception& e) {
    throw PerceptionError(path, e.what());
  }
  if (image.empty()) throw PerceptionError(path, "cannot read it as an image");
  return image;
}

cv::Mat read_color(const std::string& path) {
  // Unchanged first: IMREAD_COLOR would quietly scale a 16-bit image (a depth image given
  // as the colour one) down to 8 bits.
  const cv::Mat stored = read_image(path, cv::IMREAD_UNCHANGED);
  if (stored.depth() != CV_8U)
    throw PerceptionError(path, "a colour image must have 8-bit channels");
  cv::Mat color;
  switch (stored.channels()) {
    case 1:
      cv::cvtColor(stored, color, cv::COLOR_GRAY2BGR);
      break;
    case 3:
      color = stored;
      break;
    case 4:
      cv::cvtColor(stored, color, cv::COLOR_BGRA2BGR);
      break;
    default:
      throw PerceptionError(path, "a colour image must have 1, 3 or 4 channels");
  }
  return color;
}

Intrinsics intrinsics_of(const PinholeCamera& camera, const cv::Size& size) {
  Intrinsics intrinsics;
  intrinsics.fx = camera.fx;
  intrinsics.fy = camera.fy;
  intrinsics.width = size.width;
  intrinsics.height = size.height;
  intrinsics.cx = camera.principal_point ? camera.principal_point->x() : (size.width - 1) / 2.0;
  intrinsics.cy = camera.principal_point ? camera.principal_point->y() : (size.height - 1) / 2.0;
  return intrinsics;
}

Rgb rgb_at(const cv::Mat& bgr_image, int u, int v) {
  const cv::Vec3b& bgr = bgr_image.at<cv::Vec3b>(v, u);
  return Rgb{bgr[2], bgr[1], bgr[0]};
}

}  // namespace

engine::OptionProblems PinholeCamera::validate() const {
  engine::OptionProblems p;
  const auto positive = [&](double v, const char* field) {
    if (!(v > 0) || !std::isfinite(v)) p.push_back({field, "must be a finite number above 0"});
  };
  positive(fx, "fx");
  positive(fy, "fy");
  positive(depth_scale, "depth_scale");
  if (principal_point && !principal_point->allFinite())
    p.push_back({"principal_point", "must be finite"});
  return p;
}

RgbdFrame read_rgbd_images(const std::string& depth_path, const std::string& color_path,
                           const PinholeCamera& camera) {
  engine::require_valid_options("PinholeCamera", camera.validate());
  check_regular_file(color_path);
  // Unchanged: IMREAD_ANYDEPTH would turn a 3-channel 16-bit image into grey, a weighted
  // sum of its channels, and call that depth.
  const cv::Mat depth = read_image(depth_path, cv::IMREAD_UNCHANGED);
  if (depth.channels() != 1 || (depth.depth() != CV_16U && depth.depth() != CV_32F))
    throw PerceptionError(depth_path, "a depth image must have one 16-bit or float channel");
  const cv::Mat color = read_color(color_path);
  if (color.size() != depth.size())
    throw PerceptionError(color_path, "is " + std::to_string(color.cols) + "x" +
                                          std::to_string(color.rows) + ", its depth image " +
                                          std::to_string(depth.cols) + "x" +
                                          std::to_string(depth.rows));
  const Intrinsics intrinsics = intrinsics_of(camera, depth.size());
  cv::Mat metres;
  depth.convertTo(metres, CV_32F, depth.depth() == CV_16U ? camera.depth_scale : 1.0);
  std::vector<float> z(static_cast<std::size_t>(depth.total()));
  std::vector<Rgb> rgb(z.size());
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * depth.cols + u;
      z[i] = metres.at<float>(v, u);
      rgb[i] = rgb_at(color, u, v);
    }
  }
  return frame_from_depth(intrinsics, z, std::move(rgb));
}

RgbdFrame read_color_image(const std::string& color_path, const PinholeCamera& camera) {
  engine::require_valid_options("PinholeCamera", camera.validate());
  const cv::Mat color = read_color(color_path);
  const Intrinsics intrinsics = intrinsics_of(camera, color.size());
  std::vector<float> no_depth(static_cast<std::size_t>(color.total()), 0.0F);
  std::vector<Rgb> rgb(no_depth.size());
  for (int v = 0; v < color.rows; ++v)
    for (int u = 0; u < color.cols; ++u)
      rgb[static_cast<std::size_t>(v) * color.cols + u] = rgb_at(color, u, v);
  return frame_from_depth(intrinsics, no_depth, std::move(rgb));
}

void write_rgbd_images(const std::string& depth_path, const std::string& color_path,
                       const RgbdFrame& frame, double depth_scale) {
  require_valid(frame, "write_rgbd_images");
  if (!frame.organized()) throw PerceptionError(depth_path, "an unorganized cloud is no image");
  if (!(depth_scale > 0)) throw PerceptionError(depth_path, "the depth scale must be positive");
  detail::write_image(depth_path, detail::depth_image(frame, depth_scale));
  detail::write_image(color_path, detail::bgr_image(frame));
}

void write_annotated(const std::string& path, const RgbdFrame& frame,
                     const Annotation& annotation) {
  require_valid(frame, "write_annotated");
  if (!frame.organized())
    throw PerceptionError(path, "an unorganized cloud has no image to draw on");
  cv::Mat image = detail::bgr_image(frame);
  const cv::Scalar palette[] = {{0, 0, 255},   {0, 200, 0},   {255, 0, 0},   {0, 200, 255},
                                {255, 0, 255}, {255, 255, 0}, {0, 128, 255}, {128, 0, 255}};
  const auto pixels = static_cast<int>(frame.points.size());
  for (const FoundSegment& s : annotation.segments) {
    cv::Mat mask = cv::Mat::zeros(frame.height, frame.width, CV_8UC1);
    for (int i : s.indices)
      if (i >= 0 && i < pixels) mask.at<std::uint8_t>(i / frame.width, i % frame.width) = 255;
    std::vector<std::vector<cv::Point>> outlines;
    cv::findContours(mask, outlines, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    const auto color = static_cast<std::size_t>(std::max(s.id - 1, 0)) % std::size(palette);
    cv::drawContours(image, outlines, -1, palette[color], 2);
    const cv::Rect box = cv::boundingRect(mask);
    cv::putText(image, std::to_string(s.id), cv::Point(box.x, std::max(12, box.y - 4)),
                cv::FONT_HERSHEY_SIMPLEX, 0.6, palette[color], 2);
  }
  // Text in white with a dark edge, so that it reads over the segments' colours.
  const auto outlined_text = [&](const std::string& text, cv::Point at, double scale) {
    cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3);
    cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1);
  };
  for (const Detection& d : annotation.detections) {
    const cv::Rect box(d.x, d.y, d.width, d.height);
    cv::rectangle(image, box, cv::Scalar(0, 0, 0), 3);
    cv::rectangle(image, box, cv::Scalar(255, 255, 255), 1);
    char similarity[16];
    std::snprintf(similarity, sizeof similarity, " %.2f", d.similarity);
    outlined_text(d.model + similarity,
                  cv::Point(box.x, std::min(frame.height - 4, box.y + box.height + 14)), 0.45);
  }
  for (const Annotation::Outline& o : annotation.outlines) {
    std::vector<cv::Point> points;
    for (const Eigen::Vector2d& p : o.points) {
      if (!p.allFinite()) continue;
      const Eigen::Vector2d q = p.cwiseMax(-1e6).cwiseMin(1e6);
      points.emplace_back(static_cast<int>(std::lround(q.x())),
                          static_cast<int>(std::lround(q.y())));
    }
    if (points.size() < 2) continue;
    std::vector<cv::Point> hull;
    cv::convexHull(points, hull);
    using Style = Annotation::Outline::Style;
    // Seen: green; believed there but not seen: orange; remembered: grey and thin.
    const cv::Scalar color = o.style == Style::kSeen     ? cv::Scalar(0, 220, 0)
                             : o.style == Style::kUnseen ? cv::Scalar(0, 165, 255)
                                                         : cv::Scalar(160, 160, 160);
    cv::polylines(image, hull, true, color, o.style == Style::kRemembered ? 1 : 2);
    const cv::Rect box = cv::boundingRect(hull);
    outlined_text(o.text, cv::Point(box.x, std::max(12, box.y - 4)), 0.45);
  }
  for (const Annotation::Label& l : annotation.labels) {
    if (!l.pixel.allFinite()) continue;
    const Eigen::Vector2d p = l.pixel.cwiseMax(-1e6).cwiseMin(1e6);
    outlined_text(l.text, cv::Point(static_cast<int>(p.x()), static_cast<int>(p.y())), 0.5);
  }
  int line = 18;
  for (const std::string& note : annotation.notes) {
    cv::putText(image, note, cv::Point(8, line), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(255, 255, 255), 2);
    cv::putText(image, note, cv::Point(8, line), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0),
                1);
    line += 18;
  }
  detail::write_image(path, image);
}

}  // namespace scenekb::perception
