// The input paths added since the core was hardened, against inputs made to break them: the
// observation stream and replay (a line of tens of megabytes, a stream of 2000 distinct
// objects through --changes), perceive's images (a few KB of TIFF, JPEG, BMP and PNM
// claiming gigapixels), PLY headers claiming half a billion vertices, model and template
// files that are huge or garbage, frames whose declared size is not their data's, moved-from
// objects, and callbacks that call back. Every input is generated at test time. Each must
// end in a located error or a bounded answer: never a crash, a hang or a silent success.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>
#include <zlib.h>

#include "cli.h"
#include "scenekb/engine/engine.h"
#include "scenekb/kb/observation_stream.h"
#include "scenekb/kb/world_model.h"
#include "scenekb/perception/errors.h"
#include "scenekb/perception/images.h"
#include "scenekb/perception/linemod.h"
#include "scenekb/perception/mesh.h"
#include "scenekb/perception/model_file.h"
#include "scenekb/perception/perception.h"
#include "scenekb/perception/segmentation.h"
#include "scenekb/perception/synthetic_camera.h"

namespace scenekb {
namespace {

using ::testing::HasSubstr;

class HostileInputs : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("scenekb_hostile_inputs_" + std::to_string(::getpid()) + "_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string file(const std::string& name, const std::string& bytes) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }
  // The message of the PerceptionError `f` throws, or "no error".
  template <typename F>
  static std::string refusal(F&& f) {
    try {
      f();
    } catch (const perception::PerceptionError& e) {
      return e.what();
    }
    return "no error";
  }

  std::filesystem::path dir_;
};

std::string little_endian(std::uint64_t v, int bytes) {
  std::string s;
  for (int i = 0; i < bytes; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  return s;
}
std::string big_endian(std::uint64_t v, int bytes) {
  std::string s;
  for (int i = bytes - 1; i >= 0; --i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  return s;
}

// A little-endian TIFF header and first directory declaring `width` x `height` (LONGs), and
// a few KB of PackBits "data" that would decode into all of it.
std::string tiff_bomb(std::uint64_t width, std::uint64_t height) {
  std::string t = std::string("II*\0", 4) + little_endian(8, 4);
  t += little_endian(3, 2);  // three entries
  const auto entry = [&](int tag, int type, std::uint64_t value) {
    t += little_endian(static_cast<std::uint64_t>(tag), 2) +
         little_endian(static_cast<std::uint64_t>(type), 2) + little_endian(1, 4) +
         little_endian(value, 4);
  };
  entry(256, 4, width);
  entry(257, 4, height);
  entry(259, 3, 32773);  // PackBits
  t += little_endian(0, 4);
  t += std::string(4000, static_cast<char>(0x81));  // runs of zeros
  return t;
}

TEST_F(HostileInputs, ImagesClaimingGigapixelsAreRefusedBeforeDecodingInEveryFormat) {
  std::vector<std::pair<std::string, std::string>> bombs = {
      {"bomb.tiff", tiff_bomb(100000, 100000)},
      {"bomb.jpg", std::string("\xFF\xD8\xFF\xC0", 4) + big_endian(17, 2) + "\x08" +
                       big_endian(60000, 2) + big_endian(60000, 2) + std::string(200, '\0')},
      {"bomb.bmp", "BM" + std::string(16, '\0') + little_endian(70000, 4) +
                       little_endian(70000, 4) + std::string(30, '\0')},
      {"bomb.pgm", "P5\n# a comment\n90000 90000\n255\n" + std::string(100, '\0')},
      {"wide.tiff", tiff_bomb(10'000'000, 2)},  // few pixels a row would not pass either
  };
  for (const auto& [name, bytes] : bombs) {
    const std::string path = file(name, bytes);
    EXPECT_THAT(refusal([&] { (void)perception::read_color_image(path); }),
                HasSubstr(name + ": error: is "))
        << name;
    EXPECT_THAT(refusal([&] { (void)perception::read_rgbd_images(path, path); }),
                HasSubstr("more than the 16777216 pixels"))
        << name;
  }
  // A format whose header is not read here, and bytes of no format, are refused too.
  EXPECT_THAT(refusal([&] { (void)perception::read_color_image(file("a.gif", "GIF89a....")); }),
              HasSubstr("not an image of a format scenekb reads"));
  EXPECT_THAT(refusal([&] {
                (void)perception::read_color_image(file("big.tiff", std::string("II+\0", 4)));
              }),
              HasSubstr("BigTIFF"));
  EXPECT_THAT(refusal([&] { (void)perception::read_color_image(file("cut.tiff", "II*")); }),
              HasSubstr("not an image"));
}

TEST_F(HostileInputs, APlyHeaderClaimingHalfABillionVerticesIsRefusedBeforeAnythingIsRead) {
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 500000000\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\nproperty list uchar int "
      "vertex_indices\nend_header\n";
  const std::string path = file("huge.ply", header + std::string(1000, '\0'));
  EXPECT_THAT(refusal([&] { (void)perception::load_ply(path); }),
              HasSubstr("huge.ply:3:1: error: the header's 500000000 vertex rows need more"));
  const std::string ascii = file("huge_ascii.ply",
                                 "ply\nformat ascii 1.0\nelement vertex 4000\nproperty float x\n"
                                 "property float y\nproperty float z\nend_header\n0 0 0\n");
  EXPECT_THAT(refusal([&] { (void)perception::load_ply(ascii); }), HasSubstr("4000 vertex rows"));
  const std::string no_end =
      file("no_end.ply", "ply\nformat ascii 1.0\n" + std::string(70000, 'x'));
  EXPECT_THAT(refusal([&] { (void)perception::load_ply(no_end); }), HasSubstr("no end_header"));
  const std::string bad_type =
      file("bad_type.ply",
           "ply\nformat ascii 1.0\nelement vertex 1\nproperty quaternion x\nend_header\n1\n");
  EXPECT_THAT(refusal([&] { (void)perception::load_ply(bad_type); }),
              HasSubstr("bad_type.ply:4:1: error: an unknown property type"));
}

// A face's list count is not checked against the file before PCL reads the list: PCL reads
// the indices one by one (its reservation takes the count as a byte), so a count of four
// billion ends where the file does, as an error. The same bytes with a count of 3 are a mesh,
// so the count is what is refused.
TEST_F(HostileInputs, APlyFaceClaimingFourBillionIndicesIsAnErrorWhereTheFileEnds) {
  auto ply = [](const std::string& count) {
    return "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
           "property float y\nproperty float z\nelement face 1\nproperty list uint int "
           "vertex_indices\nend_header\n" +
           std::string(12, '\0') + little_endian(0x3f800000, 4) + std::string(12, '\0') +
           little_endian(0x3f800000, 4) + std::string(4, '\0') + count + little_endian(0, 4) +
           little_endian(1, 4) + little_endian(2, 4);
  };
  EXPECT_EQ(perception::load_ply(file("triangle.ply", ply(little_endian(3, 4)))).triangles.size(),
            1U);
  const std::string bomb = file("face_bomb.ply", ply(std::string(4, '\xff')));
  EXPECT_THAT(refusal([&] { (void)perception::load_ply(bomb); }),
              HasSubstr("face_bomb.ply: error: cannot read it as a PLY mesh"));
}

TEST_F(HostileInputs, AHugeOrGarbledModelOrTemplateFileIsRefused) {
  std::string huge = "version: 1\nmodels:\n";
  while (huge.size() < (std::size_t{17} << 20)) huge += "# padding " + std::string(100, 'x') + "\n";
  const std::string big = file("big.yaml", huge);
  EXPECT_THAT(refusal([&] { (void)perception::read_model_file(big); }),
              HasSubstr("more than a model file's"));
  const std::string models = file("models.yaml",
                                  "version: 1\nmodels:\n  - {name: cube, type: cube, color: red, "
                                  "size: small, box: [0.05, 0.05, 0.05]}\n");
  const perception::ModelFile m = perception::read_model_file(models);
  for (const std::string& garbage :
       {std::string("%YAML:1.0\n---\nnot: templates\n"), std::string(5000, '\xff'),
        std::string("%YAML:1.0\n---\nfern: [1, 2, 3\n")}) {
    const std::string path = file("templates.yml", garbage);
    EXPECT_THROW((void)perception::LinemodRecognizer::load(path, m.models),
                 perception::PerceptionError);
  }
  // A garbled file for which OpenCV's reader sizes a string beyond what a string may hold:
  // std::length_error out of cv::FileStorage (the inputs fuzzer found it).
  const std::string garbled = file(
      "garbled.yml",
      std::string("%YAML:1.0\n---\nclrul\000version: 1\nmodels:\n  - {name: cube_red, type: cube, c"
                  "olor: resmalbox, :l [0.es: 05, 0.05, 0.05]}\n  - {name: can, type: can, co[]lor:"
                  "\n blue, size: large, cybe, color: reus: 0.03, height: 0.1}}\nviews: {azimuths: "
                  "2, elevaadius: 0.03[40], distances_m: [0.9]}\n",
                  275));
  EXPECT_THROW((void)perception::LinemodRecognizer::load(garbled, m.models),
               perception::PerceptionError);
  // OpenCV's reader never ends on these two lines (the inputs fuzzer found it): refused first,
  // at the line.
  const std::string hangs = file("hangs.yml", "%YAML:1.0\n----a\n----b\n");
  EXPECT_THAT(refusal([&] { (void)perception::LinemodRecognizer::load(hangs, m.models); }),
              HasSubstr("hangs.yml:2:1: error: a line beginning '---' that is not a document"));
  // Gzipped, OpenCV inflates them itself and hung the same way: they are read inflated too.
  const std::string gzipped = (dir_ / "hangs.yml.gz").string();
  gzFile out = gzopen(gzipped.c_str(), "wb");
  ASSERT_NE(out, nullptr);
  const std::string text = "%YAML:1.0\n----a\n----b\n";
  ASSERT_EQ(gzwrite(out, text.data(), static_cast<unsigned>(text.size())),
            static_cast<int>(text.size()));
  ASSERT_EQ(gzclose(out), Z_OK);
  EXPECT_THAT(refusal([&] { (void)perception::LinemodRecognizer::load(gzipped, m.models); }),
              HasSubstr("hangs.yml.gz:2:1: error: a line beginning '---'"));
  // A gzip file cut short is refused, not read as far as it goes.
  std::ifstream whole(gzipped, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(whole)), {});
  const std::string cut = file("cut.yml.gz", bytes.substr(0, bytes.size() / 2));
  EXPECT_THAT(refusal([&] { (void)perception::LinemodRecognizer::load(cut, m.models); }),
              HasSubstr("cut.yml.gz"));
}

TEST_F(HostileInputs, AStreamLineOfTensOfMegabytesIsReportedAndSkippedInBoundedMemory) {
  const std::string tick = R"({"t": 1.0, "tick": {}})";
  std::string line = R"({"t": 0.5, "segment": {"centroid": [)";
  while (line.size() < (std::size_t{40} << 20)) line += "0.0, ";
  line += "0.0]}}";
  const std::string path = file("stream.jsonl", tick + "\n" + line + "\n" + tick + "\n");
  std::ostringstream out, err;
  EXPECT_EQ(cli::run({"replay", "--rules", SCENEKB_TABLETOP_RULES, path}, out, err), 1);
  EXPECT_THAT(err.str(), HasSubstr("stream.jsonl:2:1: error: a line longer than the limit of"));
  EXPECT_THAT(out.str(), HasSubstr("step 3 t=1.0 tick"));
  // The reader alone, with the default limit too.
  std::istringstream in(tick + "\n" + line + "\n" + tick + "\n");
  rules::Diagnostics d;
  EXPECT_EQ(kb::read_observations(in, d).size(), 2U);
  EXPECT_EQ(d.error_count(), 1U);
}

// Replay with --changes prints what each step changed: its output grows with the steps, not
// with steps times objects (the whole KB a line was N^2 for N objects).
TEST_F(HostileInputs, TwoThousandDistinctObjectsCostChangeLinesOfTheirOwnSize) {
  std::ostringstream stream;
  for (int i = 0; i < 2000; ++i) {
    const int row = i / 50, column = i % 50;  // a grid 30 cm apart
    stream
        << R"({"t": )" << i << R"(, "recognition": {"source": "s", "type": "cube", "position": [)"
        << column * 0.3 << ", " << row * 0.3
        << R"(, 0.025], "orientation": [1, 0, 0, 0], "extents": [0.05, 0.05, 0.05], "similarity": 1}})"
        << "\n";
  }
  const std::string path = file("many.jsonl", stream.str());
  std::ostringstream full, changes, err;
  ASSERT_EQ(cli::run({"replay", "--rules", SCENEKB_TABLETOP_RULES, path, "--json", "--changes"},
                     changes, err),
            0)
      << err.str();
  std::istringstream lines(changes.str());
  std::size_t longest = 0, count = 0;
  for (std::string l; std::getline(lines, l); ++count) longest = std::max(longest, l.size());
  EXPECT_EQ(count, 2000U);
  EXPECT_LT(longest, 4000U);  // one object and its facts, whatever the KB holds
}

TEST_F(HostileInputs, AFrameWhoseDeclaredSizeIsNotItsDataIsRefusedEverywhere) {
  const perception::RenderedFrame f =
      perception::SyntheticCamera().render({}, perception::Head{}.camera_pose());
  std::vector<perception::RgbdFrame> broken(4, f.frame);
  broken[0].width += 7;                // more pixels than points
  broken[1].colors.resize(10);         // colours short
  broken[2].intrinsics->height = 100;  // intrinsics of another image
  broken[3].height = -1;               // no size at all
  for (std::size_t k = 0; k < broken.size(); ++k) {
    const perception::RgbdFrame& b = broken[k];
    SCOPED_TRACE("frame " + std::to_string(k));
    EXPECT_THROW((void)perception::segment_tabletop(b), std::invalid_argument);
    EXPECT_THROW((void)perception::fit_table(b), std::invalid_argument);
    EXPECT_THROW(
        perception::write_rgbd_images((dir_ / "d.png").string(), (dir_ / "c.png").string(), b),
        std::invalid_argument);
    EXPECT_THROW(perception::write_annotated((dir_ / "a.png").string(), b, {}),
                 std::invalid_argument);
    perception::PerceptionOptions segments_only;
    segments_only.linemod_hs.enabled = false;
    segments_only.segment_classifier.enabled = false;
    perception::Perception runner(segments_only);
    EXPECT_THROW((void)runner.process(b, f.camera, 0.0), std::invalid_argument);
  }
}

TEST_F(HostileInputs, MovedFromObjectsThrowInsteadOfCrashing) {
  perception::SyntheticCamera camera;
  perception::SyntheticCamera taken = std::move(camera);
  EXPECT_THROW(
      (void)camera.render({}, perception::Head{}.camera_pose()),  // NOLINT(bugprone-use-after-move)
      std::logic_error);
  EXPECT_NO_THROW((void)taken.render({}, perception::Head{}.camera_pose()));
  const std::string models = file("models.yaml",
                                  "version: 1\nmodels:\n  - {name: cube, type: cube, color: red, "
                                  "size: small, box: [0.05, 0.05, 0.05]}\nviews: {azimuths: 2, "
                                  "elevations_deg: [45], distances_m: [0.9]}\n");
  const perception::ModelFile m = perception::read_model_file(models);
  perception::LinemodRecognizer recognizer(m.models, m.views);
  perception::LinemodRecognizer other = std::move(recognizer);
  const perception::RenderedFrame f = taken.render({}, perception::Head{}.camera_pose());
  // NOLINTNEXTLINE(bugprone-use-after-move): what a moved-from recognizer does is the test
  EXPECT_THROW((void)recognizer.detect(f.frame, 0.9), std::logic_error);
  EXPECT_THROW((void)recognizer.models(), std::logic_error);
  EXPECT_THROW(recognizer.save((dir_ / "t.yml").string()), std::logic_error);
  EXPECT_NO_THROW((void)other.detect(f.frame, 0.9));
  engine::Engine engine;
  engine::Engine moved = std::move(engine);
  EXPECT_THROW((void)engine.fact_count(), engine::EngineError);  // NOLINT(bugprone-use-after-move)
}

// Callbacks that call back into what called them: refused with an error, never a nested
// half-done operation.
TEST_F(HostileInputs, CallbacksThatCallBackAreRefused) {
  kb::WorldModel model(SCENEKB_TABLETOP_RULES);
  int called = 0, subscribed_later = 0;
  std::string refused;
  model.subscribe([&](const engine::ChangeSet&) {
    ++called;
    (void)model.objects();  // reading is allowed
    try {
      model.observe(kb::Observation{1.0, kb::Tick{}});
    } catch (const std::logic_error& e) {
      refused = e.what();
    }
    // Subscribing from a listener is allowed: the new one hears the next change.
    if (called == 1) model.subscribe([&](const engine::ChangeSet&) { ++subscribed_later; });
  });
  model.observe(kb::Observation{0.0, kb::Tick{}});
  EXPECT_EQ(called, 1);
  EXPECT_THAT(refused, HasSubstr("called from a listener"));
  EXPECT_EQ(subscribed_later, 0);
  model.observe(kb::Observation{0.5, kb::Tick{}});
  EXPECT_EQ(subscribed_later, 1);

  // A built-in that calls the engine fails, as a runtime issue: the engine is mid-operation.
  engine::Engine e;
  e.builtins().add("peek", 1, [&](std::span<const engine::Term> a) {
    (void)e.fact_count();
    return a[0];
  });
  e.add_rule(engine::RuleBuilder("r")
                 .when("p", {engine::var("X")})
                 .test(engine::Expr::call("peek", {engine::ev("X")}))
                 .then("q", {engine::var("X")}));
  e.assert_fact(e.parse_atom("p(1)"));
  EXPECT_FALSE(e.holds(e.parse_atom("q(1)")));
  ASSERT_FALSE(e.runtime_issues().empty());
  EXPECT_THAT(e.runtime_issues().front().message, HasSubstr("from inside a built-in function"));

  // A source that calls the runner back.
  class Recursive : public perception::Source {
   public:
    explicit Recursive(perception::Perception*& runner) : runner_(runner) {}
    [[nodiscard]] std::string name() const override { return "recursive"; }
    std::vector<kb::Observation> observe(perception::FrameContext& frame) override {
      (void)runner_->process(frame.frame(), frame.camera(), frame.time());
      return {};
    }

   private:
    perception::Perception*& runner_;
  };
  perception::Perception* self = nullptr;
  perception::Perception runner;
  self = &runner;
  runner.add(std::make_unique<Recursive>(self));
  const perception::RenderedFrame f =
      perception::SyntheticCamera().render({}, perception::Head{}.camera_pose());
  EXPECT_THAT([&] { (void)runner.process(f.frame, f.camera, 0.0); },
              ::testing::ThrowsMessage<std::logic_error>(HasSubstr("called from a source")));
}

}  // namespace
}  // namespace scenekb
