#include "scenekb/perception/images.h"

#include <cmath>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cv_images.h"
#include "scenekb/perception/errors.h"

namespace scenekb::perception {

RgbdFrame read_rgbd_images(const std::string& depth_path, const std::string& color_path,
                           const PinholeCamera& camera) {
  for (const std::string* path : {&depth_path, &color_path})
    if (!std::filesystem::is_regular_file(*path))
      throw PerceptionError(*path, "is not a regular file");
  const cv::Mat depth = cv::imread(depth_path, cv::IMREAD_ANYDEPTH);
  if (depth.empty()) throw PerceptionError(depth_path, "cannot read it as an image");
  if (depth.channels() != 1 || (depth.depth() != CV_16U && depth.depth() != CV_32F))
    throw PerceptionError(depth_path, "a depth image must have one 16-bit or float channel");
  const cv::Mat color = cv::imread(color_path, cv::IMREAD_COLOR);
  if (color.empty()) throw PerceptionError(color_path, "cannot read it as an image");
  if (color.size() != depth.size())
    throw PerceptionError(color_path, "is " + std::to_string(color.cols) + "x" +
                                          std::to_string(color.rows) + ", its depth image " +
                                          std::to_string(depth.cols) + "x" +
                                          std::to_string(depth.rows));
  Intrinsics intrinsics;
  intrinsics.fx = camera.fx;
  intrinsics.fy = camera.fy;
  intrinsics.width = depth.cols;
  intrinsics.height = depth.rows;
  intrinsics.cx = camera.principal_point ? camera.principal_point->x() : (depth.cols - 1) / 2.0;
  intrinsics.cy = camera.principal_point ? camera.principal_point->y() : (depth.rows - 1) / 2.0;
  if (!(intrinsics.fx > 0) || !(intrinsics.fy > 0) || !(camera.depth_scale > 0))
    throw PerceptionError(depth_path, "focal lengths and the depth scale must be positive");
  cv::Mat metres;
  depth.convertTo(metres, CV_32F, depth.depth() == CV_16U ? camera.depth_scale : 1.0);
  std::vector<float> z(static_cast<std::size_t>(depth.total()));
  std::vector<Rgb> rgb(z.size());
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * depth.cols + u;
      z[i] = metres.at<float>(v, u);
      const cv::Vec3b& bgr = color.at<cv::Vec3b>(v, u);
      rgb[i] = Rgb{bgr[2], bgr[1], bgr[0]};
    }
  }
  return frame_from_depth(intrinsics, z, std::move(rgb));
}

namespace {

void write_image(const std::string& path, const cv::Mat& image) {
  bool written = false;
  try {
    written = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw PerceptionError(path, e.what());
  }
  if (!written) throw PerceptionError(path, "cannot write the image (is the extension known?)");
}

}  // namespace

void write_rgbd_images(const std::string& depth_path, const std::string& color_path,
                       const RgbdFrame& frame, double depth_scale) {
  if (!frame.organized()) throw PerceptionError(depth_path, "an unorganized cloud is no image");
  if (!(depth_scale > 0)) throw PerceptionError(depth_path, "the depth scale must be positive");
  write_image(depth_path, detail::depth_image(frame, depth_scale));
  write_image(color_path, detail::bgr_image(frame));
}

void write_annotated(const std::string& path, const RgbdFrame& frame,
                     const Segmentation& segmentation,
                     const std::vector<SegmentRelation>& relations) {
  if (!frame.organized())
    throw PerceptionError(path, "an unorganized cloud has no image to draw on");
  cv::Mat image = detail::bgr_image(frame);
  const cv::Scalar palette[] = {{0, 0, 255},   {0, 200, 0},   {255, 0, 0},   {0, 200, 255},
                                {255, 0, 255}, {255, 255, 0}, {0, 128, 255}, {128, 0, 255}};
  for (const FoundSegment& s : segmentation.segments) {
    cv::Mat mask = cv::Mat::zeros(frame.height, frame.width, CV_8UC1);
    for (int i : s.indices) mask.at<std::uint8_t>(i / frame.width, i % frame.width) = 255;
    std::vector<std::vector<cv::Point>> outlines;
    cv::findContours(mask, outlines, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    const cv::Scalar& color = palette[static_cast<std::size_t>(s.id - 1) % std::size(palette)];
    cv::drawContours(image, outlines, -1, color, 2);
    const cv::Rect box = cv::boundingRect(mask);
    cv::putText(image, std::to_string(s.id), cv::Point(box.x, std::max(12, box.y - 4)),
                cv::FONT_HERSHEY_SIMPLEX, 0.6, color, 2);
  }
  int line = 18;
  for (const SegmentRelation& r : relations) {
    std::string text = r.name + "(";
    for (std::size_t k = 0; k < r.segments.size(); ++k)
      text += (k > 0 ? ", " : "") + std::to_string(r.segments[k]);
    text += ")";
    cv::putText(image, text, cv::Point(8, line), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(255, 255, 255), 2);
    cv::putText(image, text, cv::Point(8, line), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0),
                1);
    line += 18;
  }
  write_image(path, image);
}

}  // namespace scenekb::perception
