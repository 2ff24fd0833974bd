// Depth segmentation (segmentation.h) as a source of the perception runner (source.h): the
// objects on the frame's table, reported as segments in the world frame, and left in the
// frame's context for the sources after it (LINE-MOD searches around them).
#pragma once

#include <string>
#include <string_view>

#include "scenekb/perception/segmentation.h"
#include "scenekb/perception/source.h"

namespace scenekb::perception {

class SegmentationSource : public Source {
 public:
  static constexpr std::string_view kName = "segmentation";

  /// The table is the frame context's (fitted with the runner's options, once a frame); of
  /// `options`, the fields that find the objects on it are used. @throws
  /// engine::InvalidOptions for options with a problem (SegmenterOptions::validate()).
  explicit SegmentationSource(SegmenterOptions options = {}, std::string name = std::string(kName));

  [[nodiscard]] std::string name() const override { return name_; }
  /// No segments when the frame has no table.
  std::vector<kb::Observation> observe(FrameContext& context) override;

  [[nodiscard]] const SegmenterOptions& options() const { return options_; }

 private:
  SegmenterOptions options_;
  std::string name_;
};

}  // namespace scenekb::perception
