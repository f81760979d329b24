// `think2sing render` end to end: the real binary on a synthetic 3 s jaw motion with a song and
// subtitles; the MP4 checked with ffprobe and frames decoded with ffmpeg.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include <unistd.h>
#include <nlohmann/json.hpp>

#include "test-support.h"
#include "think2sing/head/head-model.h"
#include "think2sing/io/wav-file.h"
#include "think2sing/motion/motion-file.h"
#include "think2sing/render/png-writer.h"

namespace fs = std::filesystem;
using namespace t2s;

namespace {

constexpr double kSeconds = 3.0;

struct Inputs {
  fs::path dir, motion, turned, song, short_song, subtitles;
};

// Made once: 3 s of jaw open/close, a turned-head variant, a 4 s and a 1 s song, subtitles.
const Inputs& inputs() {
  static const Inputs in = [] {
    Inputs i;
    // per process: ctest runs each test of this file as its own process, in parallel
    i.dir = test::scratch_dir("render-integration-" + std::to_string(::getpid()));
    const auto head = load_head_model("t2s-head-v1");
    auto m = MotionSequence::zeros(static_cast<std::size_t>(kSeconds * 30), head->num_expressions(), 30.0f, head->id());
    m.expression_names = head->expression_names();
    for (std::size_t t = 0; t < m.frames(); ++t) {
      m.jaw_pose[t * 3] = static_cast<float>(0.15 - 0.15 * std::cos(2.0 * M_PI * static_cast<double>(t) / 30.0));
    }
    i.motion = i.dir / "jaw.npz";
    write_motion(i.motion, m);
    for (std::size_t t = 0; t < m.frames(); ++t) m.neck_pose[t * 3 + 1] = 0.4f;
    i.turned = i.dir / "turned.npz";
    write_motion(i.turned, m);
    auto tone = [](double seconds, int rate) {
      std::vector<float> s(static_cast<std::size_t>(seconds * rate));
      for (std::size_t k = 0; k < s.size(); ++k) s[k] = 0.3f * static_cast<float>(std::sin(2.0 * M_PI * 220.0 * k / rate));
      return s;
    };
    i.song = i.dir / "song.wav";
    write_wav(i.song, tone(4.0, 22050), 22050);  // longer than the motion: cut
    i.short_song = i.dir / "short.wav";
    write_wav(i.short_song, tone(1.0, 44100), 44100);  // shorter: padded with silence
    i.subtitles = i.dir / "subs.srt";
    test::write_file(i.subtitles,
                     "1\n00:00:00,000 --> 00:00:03,000\nmouth: open wide and close\n\n"
                     "2\n00:00:00,500 --> 00:00:02,500\neyebrows: raise slightly\n");
    return i;
  }();
  return in;
}

test::RunResult render(const std::string& args) { return test::run_think2sing("-q render " + args); }

nlohmann::json ffprobe(const fs::path& video) {
  const auto r = test::run_command("ffprobe -v error -show_streams -show_format -of json '" + video.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return nlohmann::json::parse(r.output, nullptr, false);
}

const nlohmann::json* stream(const nlohmann::json& probe, const std::string& type) {
  for (const auto& s : probe["streams"]) {
    if (s["codec_type"] == type) return &s;
  }
  return nullptr;
}

// The frame at `seconds`, decoded by ffmpeg to RGB (also saved as PNG beside it for a person).
RgbImage frame_at(const fs::path& video, double seconds, int width, int height) {
  const fs::path raw = video.string() + ".rgb", png = video.string() + ".png";
  const std::string ss = std::to_string(seconds);
  auto r = test::run_command("ffmpeg -v error -y -ss " + ss + " -i '" + video.string() + "' -frames:v 1 '" + png.string() +
                             "' -ss " + ss + " -i '" + video.string() + "' -map 1:v -frames:v 1 -f rawvideo -pix_fmt rgb24 '" +
                             raw.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  RgbImage img(width, height);
  const std::string bytes = test::read_file(raw);
  EXPECT_EQ(bytes.size(), img.pixels.size());
  if (bytes.size() == img.pixels.size()) std::copy(bytes.begin(), bytes.end(), img.pixels.begin());
  return img;
}

// Mean absolute difference of the red channel between the box [x0, x0 + 64) x [y0, y0 + 64) and
// the left edge column of the same rows (the backdrop).
double centre_contrast(const RgbImage& img, int x0, int y0) {
  double sum = 0.0;
  for (int y = y0; y < y0 + 64; ++y) {
    for (int x = x0; x < x0 + 64; ++x) sum += std::abs(img.at(x, y)[0] - img.at(x0 - x0 % 512 + 2, y)[0]);
  }
  return sum / (64.0 * 64.0);
}

int bright_pixels(const RgbImage& img, int y0, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = 0; x < img.width; ++x) n += img.at(x, y)[0] > 200 && img.at(x, y)[1] > 200 && img.at(x, y)[2] > 200;
  }
  return n;
}

TEST(RenderCli, WritesH264AndAacOfTheMotionsDuration) {
  const Inputs& in = inputs();
  const fs::path out = in.dir / "video.mp4";
  auto r = render("'" + in.motion.string() + "' --audio '" + in.song.string() + "' --subtitles '" + in.subtitles.string() +
                  "' -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto probe = ffprobe(out);
  ASSERT_FALSE(probe.is_discarded());
  const auto* video = stream(probe, "video");
  const auto* audio = stream(probe, "audio");
  ASSERT_NE(video, nullptr) << probe.dump();
  ASSERT_NE(audio, nullptr) << probe.dump();
  EXPECT_EQ((*video)["codec_name"], "h264");
  EXPECT_EQ((*video)["pix_fmt"], "yuv420p");
  EXPECT_EQ((*video)["width"], 512);
  EXPECT_EQ((*video)["height"], 512);
  EXPECT_EQ((*video)["nb_frames"], "90");
  EXPECT_EQ((*video)["avg_frame_rate"], "30/1");
  EXPECT_NEAR(std::stod((*video)["duration"].get<std::string>()), kSeconds, 0.1);
  EXPECT_EQ((*audio)["codec_name"], "aac");
  EXPECT_EQ((*audio)["sample_rate"], "48000");
  EXPECT_NEAR(std::stod((*audio)["duration"].get<std::string>()), kSeconds, 0.1);
  EXPECT_NEAR(std::stod(probe["format"]["duration"].get<std::string>()), kSeconds, 0.1);
  for (const auto& e : fs::directory_iterator(in.dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }

  // 1 s in: the head in the middle, both captions (mouth and eyebrows) in the bottom rows.
  const RgbImage frame = frame_at(out, 1.0, 512, 512);
  EXPECT_GT(centre_contrast(frame, 224, 160), 20.0);
  EXPECT_GT(bright_pixels(frame, 512 - 12 - 40, 512 - 12), 300);

  // The same without subtitles: the head alone, no caption text.
  const fs::path plain = in.dir / "plain.mp4";
  r = render("'" + in.motion.string() + "' -o '" + plain.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto plain_probe = ffprobe(plain);
  EXPECT_EQ(stream(plain_probe, "audio"), nullptr);  // silent
  const RgbImage bare = frame_at(plain, 1.0, 512, 512);
  EXPECT_GT(centre_contrast(bare, 224, 160), 20.0);
  int caption_diff = 0, head_diff = 0;
  for (int y = 0; y < 512; ++y) {
    for (int x = 0; x < 512; ++x) {
      const bool differs = std::abs(frame.at(x, y)[1] - bare.at(x, y)[1]) > 40;
      (y >= 512 - 12 - 40 ? caption_diff : head_diff) += differs;
    }
  }
  EXPECT_GT(caption_diff, 1000);
  EXPECT_LT(head_diff, 200);  // only coding noise above the captions
}

TEST(RenderCli, CompareDoublesTheWidthAndShortAudioIsPadded) {
  const Inputs& in = inputs();
  const fs::path out = in.dir / "compare.mp4";
  auto r = render("'" + in.motion.string() + "' --compare '" + in.turned.string() + "' --audio '" + in.short_song.string() +
                  "' -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto probe = ffprobe(out);
  const auto* video = stream(probe, "video");
  const auto* audio = stream(probe, "audio");
  ASSERT_NE(video, nullptr);
  ASSERT_NE(audio, nullptr);
  EXPECT_EQ((*video)["width"], 1024);
  EXPECT_EQ((*video)["height"], 512);
  EXPECT_EQ((*audio)["sample_rate"], "44100");
  EXPECT_NEAR(std::stod((*audio)["duration"].get<std::string>()), kSeconds, 0.1);
  EXPECT_NEAR(std::stod((*video)["duration"].get<std::string>()), kSeconds, 0.1);
  const RgbImage frame = frame_at(out, 0.5, 1024, 512);
  EXPECT_GT(centre_contrast(frame, 224, 160), 20.0);
  EXPECT_GT(centre_contrast(frame, 512 + 224, 160), 20.0);
  EXPECT_GT(bright_pixels(frame, 0, 40), 100);  // the two labels
}

TEST(RenderCli, AudioIsInSyncWithTheVideo) {
  const Inputs& in = inputs();
  // Silence with a click at 1.000 s, at 16 kHz (resampled to 48 kHz for the video).
  std::vector<float> click(16000 * 2, 0.0f);
  for (int k = 0; k < 80; ++k) click[16000 + static_cast<std::size_t>(k)] = 0.8f;
  write_wav(in.dir / "click.wav", click, 16000);
  const fs::path out = in.dir / "click.mp4";
  auto r = render("'" + in.motion.string() + "' --audio '" + (in.dir / "click.wav").string() + "' -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path pcm = in.dir / "click.f32";
  r = test::run_command("ffmpeg -v error -y -i '" + out.string() + "' -map 0:a -f f32le -ac 1 -ar 48000 '" + pcm.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string bytes = test::read_file(pcm);
  std::vector<float> samples(bytes.size() / sizeof(float));
  std::memcpy(samples.data(), bytes.data(), samples.size() * sizeof(float));
  EXPECT_NEAR(static_cast<double>(samples.size()) / 48000.0, kSeconds, 0.03);
  std::size_t onset = 0;
  while (onset < samples.size() && std::abs(samples[onset]) < 0.2f) ++onset;
  ASSERT_LT(onset, samples.size()) << "the click is lost";
  EXPECT_NEAR(static_cast<double>(onset) / 48000.0, 1.0, 0.005);  // within 5 ms (a sixth of a frame)
}

TEST(RenderCli, BadOutputsAndInputsAreUserErrors) {
  const Inputs& in = inputs();
  auto r = render("'" + in.motion.string() + "' -o '" + (in.dir / "video.avi").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(".mp4"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(in.dir / "video.avi"));

  test::write_file(in.dir / "broken.wav", "not audio, just some bytes that are long enough to be a header");
  r = render("'" + in.motion.string() + "' --audio '" + (in.dir / "broken.wav").string() + "' -o '" +
             (in.dir / "broken.mp4").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.output.rfind("error: cannot read '", 0), 0u) << r.output;
  EXPECT_NE(r.output.find("broken.wav"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(in.dir / "broken.mp4"));

  r = render("'" + in.motion.string() + "' --size 511 -o '" + (in.dir / "odd.mp4").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(in.dir / "odd.mp4"));

  // --gallery still writes stills.
  r = render("--gallery --size 64 -o '" + (in.dir / "gallery").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(in.dir / "gallery" / "contact-sheet.png"));
}

}  // namespace
