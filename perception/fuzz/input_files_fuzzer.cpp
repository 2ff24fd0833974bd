// libFuzzer target: any bytes as one of perception's input files, chosen by the first byte:
// a model file, a PLY mesh, an image (its header alone, then OpenCV's decoding of what the
// header lets through), a LINE-MOD templates file, or a scenario. Each is read or refused with a
// PerceptionError (or, for a model file's sizes, the options' InvalidOptions), never a crash
// or another exception.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "image_header.h"
#include "scenekb/perception/errors.h"
#include "scenekb/perception/images.h"
#include "scenekb/perception/linemod.h"
#include "scenekb/perception/mesh.h"
#include "scenekb/perception/model_file.h"
#include "scenekb/perception/scenario.h"

namespace {

namespace sp = scenekb::perception;

// A file of this process's own, rewritten for every input.
std::string write_input(const char* extension, const std::uint8_t* data, std::size_t size) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("scenekb_fuzz_" + std::to_string(::getpid()) + extension))
                               .string();
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

const std::vector<sp::ObjectModel>& models() {
  static const std::vector<sp::ObjectModel> kModels = [] {
    sp::ObjectModel m;
    m.name = "cube_red";
    m.type = "cube";
    m.color = "red";
    m.size = "small";
    m.extents = Eigen::Vector3d(0.05, 0.05, 0.05);
    m.mesh = std::make_shared<const sp::TriangleMesh>(sp::make_box(m.extents));
    return std::vector<sp::ObjectModel>{m};
  }();
  return kModels;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t kind = data[0] % 5;
  ++data;
  --size;
  try {
    switch (kind) {
      case 0:
        (void)sp::read_model_file(write_input(".yaml", data, size));
        break;
      case 1:
        (void)sp::load_ply(write_input(".ply", data, size));
        break;
      case 2: {
        const auto header = sp::detail::read_image_header(
            std::string_view(reinterpret_cast<const char*>(data), size));
        if (header.header && header.header->width * header.header->height > (1U << 16))
          break;  // a fuzzer's time is better spent than on decoding big pictures
        (void)sp::read_color_image(write_input(".img", data, size));
        break;
      }
      case 4:
        (void)sp::read_scenario(write_input(".scenario.yaml", data, size));
        break;
      default:
        (void)sp::LinemodRecognizer::load(write_input(".yml", data, size), models());
        break;
    }
  } catch (const sp::PerceptionError&) {
  } catch (const scenekb::engine::InvalidOptions&) {
  }
  return 0;
}
