#include "template_checks.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <string>

#include <zlib.h>

#include "scenekb/perception/errors.h"

namespace scenekb::perception::detail {

namespace {

void check_line(const std::string& text, int line, const std::string& path) {
  if (text.rfind("---", 0) != 0) return;
  if (text.find_first_not_of(" \t\r\n", 3) != std::string::npos)
    throw PerceptionError(engine::SourceLocation{path, line, 1},
                          "a line beginning '---' that is not a document marker alone "
                          "(OpenCV's reader does not end on such lines)");
}

// A gzip file's lines, inflated as OpenCV will (it reads .gz itself, and hangs on the same
// lines). A line longer than the buffer is read in pieces; only a piece at a line's start
// is checked, which is where the marker is.
void check_gzip_text(const std::string& path) {
  gzFile in = gzopen(path.c_str(), "rb");
  if (in == nullptr) return;  // FileStorage says it cannot open it
  std::string buffer(4096, '\0');
  int line = 1;
  bool at_start = true;
  try {
    while (gzgets(in, buffer.data(), static_cast<int>(buffer.size())) != nullptr) {
      const std::string piece(buffer.data(), std::strlen(buffer.data()));  // up to its NUL
      if (at_start) check_line(piece, line, path);
      at_start = !piece.empty() && piece.back() == '\n';
      line += at_start ? 1 : 0;
    }
    int status = Z_OK;
    const char* message = gzerror(in, &status);
    if (status != Z_OK && status != Z_STREAM_END)
      throw PerceptionError(path, std::string("not a readable gzip file: ") + message);
  } catch (...) {
    gzclose(in);
    throw;
  }
  gzclose(in);
}

}  // namespace

void check_template_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return;  // FileStorage says it cannot open it
  if (in.peek() == 0x1f) {
    in.close();
    check_gzip_text(path);
    return;
  }
  int line = 0;
  for (std::string text; std::getline(in, text);) check_line(text, ++line, path);
}

namespace {

int whole(const cv::FileNode& node, const char* name, int low, int high, const std::string& path) {
  if (!node.isInt())
    throw PerceptionError(path, std::string("'") + name + "' must be a whole number");
  const int value = static_cast<int>(node);
  if (value < low || value > high)
    throw PerceptionError(path, std::string("'") + name + "' must be within " +
                                    std::to_string(low) + ".." + std::to_string(high) + ", not " +
                                    std::to_string(value));
  return value;
}

}  // namespace

void check_detector_node(const cv::FileNode& root, bool use_depth, const std::string& path) {
  const int levels = whole(root["pyramid_levels"], "pyramid_levels", 1, 4, path);
  const cv::FileNode t = root["T"];
  if (!t.isSeq() || static_cast<int>(t.size()) != levels)
    throw PerceptionError(path, "'T' must list one spread per pyramid level");
  for (const cv::FileNode& level : t) (void)whole(level, "T", 1, 16, path);
  const cv::FileNode modalities = root["modalities"];
  const std::vector<std::string> expected =
      use_depth ? std::vector<std::string>{"ColorGradient", "DepthNormal"}
                : std::vector<std::string>{"ColorGradient"};
  if (!modalities.isSeq() || modalities.size() != expected.size())
    throw PerceptionError(path, "the modalities do not fit use_depth");
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const cv::FileNode m = modalities[static_cast<int>(k)];
    if (!m.isMap() || static_cast<std::string>(m["type"]) != expected[k])
      throw PerceptionError(path, "modality " + std::to_string(k) + " must be " + expected[k]);
    (void)whole(m["num_features"], "num_features", 1, 8191, path);
  }
}

void check_templates(const cv::linemod::Detector& detector, const std::string& path) {
  const int levels = detector.pyramidLevels();
  const std::size_t parts = detector.getModalities().size() * static_cast<std::size_t>(levels);
  for (const cv::String& name : detector.classIds()) {
    const int n = detector.numTemplates(name);
    for (int id = 0; id < n; ++id) {
      const std::vector<cv::linemod::Template>& ts = detector.getTemplates(name, id);
      const std::string which = "template " + std::to_string(id) + " of '" + name + "'";
      if (ts.size() != parts)
        throw PerceptionError(path, which + " has " + std::to_string(ts.size()) + " parts, not " +
                                        std::to_string(parts));
      for (const cv::linemod::Template& t : ts) {
        if (t.width < 1 || t.height < 1 || t.width > 4096 || t.height > 4096)
          throw PerceptionError(path, which + " has a size out of 1..4096");
        if (t.pyramid_level < 0 || t.pyramid_level >= levels)
          throw PerceptionError(path, which + " is on a pyramid level that does not exist");
        if (t.features.empty()) throw PerceptionError(path, which + " has no features");
        for (const cv::linemod::Feature& f : t.features) {
          // Built only for an error: a file holds about a hundred thousand features.
          auto feature = [&] {
            return which + " has a feature at (" + std::to_string(f.x) + ", " +
                   std::to_string(f.y) + ") of label " + std::to_string(f.label);
          };
          // OpenCV puts features on the box's far edges too: x == width is inside.
          if (f.x < 0 || f.y < 0 || f.x > t.width || f.y > t.height)
            throw PerceptionError(path, feature() + ", outside its " + std::to_string(t.width) +
                                            "x" + std::to_string(t.height) + " box");
          if (f.label < 0 || f.label > 7)
            throw PerceptionError(path, feature() + ": labels are 0..7");
        }
      }
    }
  }
}

double finite_number(const cv::FileNode& node, const char* name, double bound,
                     const std::string& path) {
  if (!node.isReal() && !node.isInt())
    throw PerceptionError(path, std::string("a view's '") + name + "' must be a number");
  const double value = static_cast<double>(node);
  if (!std::isfinite(value) || std::abs(value) > bound)
    throw PerceptionError(path, std::string("a view's '") + name + "' must be finite, within +-" +
                                    std::to_string(bound));
  return value;
}

Eigen::Isometry3d view_pose(const cv::FileNode& node, const std::string& path) {
  cv::Mat pose;
  node >> pose;
  if (pose.rows != 4 || pose.cols != 4 || pose.type() != CV_64F)
    throw PerceptionError(path, "a view's pose is not a 4x4 matrix of doubles");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = pose.at<double>(r, c);
  const Eigen::Matrix3d rotation = m.topLeftCorner<3, 3>();
  if (!m.allFinite() || !m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1)) ||
      !(rotation.transpose() * rotation).isApprox(Eigen::Matrix3d::Identity(), 1e-6) ||
      !(rotation.determinant() > 0) || m.topRightCorner<3, 1>().norm() > 100)
    throw PerceptionError(path, "a view's pose is not a rigid motion");
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotation;
  t.translation() = m.topRightCorner<3, 1>();
  return t;
}

cv::Mat histogram(const cv::FileNode& node, int hue_bins, int saturation_bins,
                  const std::string& path) {
  cv::Mat h;
  node >> h;
  if (h.type() != CV_32F || h.rows != hue_bins || h.cols != saturation_bins)
    throw PerceptionError(path, "a histogram is not " + std::to_string(hue_bins) + "x" +
                                    std::to_string(saturation_bins) + " floats");
  for (int r = 0; r < h.rows; ++r)
    for (int c = 0; c < h.cols; ++c) {
      const float v = h.at<float>(r, c);
      if (!std::isfinite(v) || v < 0) throw PerceptionError(path, "a histogram has a bad bin");
    }
  return h;
}

}  // namespace scenekb::perception::detail
