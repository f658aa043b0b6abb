// amaius detect: YOLO over a video (paper-style CSV, annotated video) or over a folder of
// images (with --gt: precision and recall per obstacle class).
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <thread>

#include "core/logging.h"
#include "daemon/cli_common.h"
#include "daemon/commands.h"
#include "daemon/progress_line.h"
#include "detect/annotate.h"
#include "detect/detection_metrics.h"
#include "core/detections_csv.h"
#include "detect/detector_pool.h"
#include "drivers/video/video_file_reader.h"
#include "drivers/video/video_file_writer.h"

namespace amaius {
namespace {

namespace fs = std::filesystem;

CommandLine Spec() {
  CommandLine cli("amaius detect (--video FILE --out CSV | --images DIR [--gt CSV]) [options]",
                  "Runs the YOLO obstacle detector over a video or a folder of images and writes\n"
                  "detections as CSV (frame,t,class,confidence,x,y,w,h; t in seconds, boxes in\n"
                  "pixels). With --images and --gt, prints precision and recall per class.");
  cli.Option("video", "FILE", "input video: .h264 (Annex-B), .mp4, .mkv")
      .Option("images", "DIR", "input folder of .jpg/.png images, taken in name order")
      .Option("out", "CSV", "detections CSV to write (required with --video)")
      .Option("gt", "CSV", "with --images: ground-truth boxes (image,class,x,y,w,h,...) to score")
      .Option("model", "NAME", "detector model name or .cfg path (detector.model)")
      .Option("annotated", "FILE", "with --video: also write the video with boxes drawn (.mp4)")
      .Option("every", "N", "detect on every Nth frame only (default 1)")
      .Option("workers", "N", "detector threads, one network each (detector.workers)")
      .Option("camera", "PROFILE",
              "camera profile whose detector input size to use (camera.profile); "
              "detector.input_width_px and input_height_px go before it")
      .Flag("all-classes", "keep all 80 COCO classes instead of the obstacle classes")
      .Flag("progress", "show progress even when stderr is not a terminal")
      .Flag("quiet", "no progress line");
  AddCommonOptions(cli);
  return cli;
}

struct Run {
  CommonSetup setup;
  ModelFiles model;
  YoloOptions options;
};

Run Prepare(const CommandLine& cli) {
  std::vector<std::string> overrides;
  if (cli.Has("model")) overrides.push_back("detector.model=\"" + cli.Get("model") + "\"");
  if (cli.Has("workers")) overrides.push_back("detector.workers=" + cli.Get("workers"));
  if (cli.Has("all-classes")) overrides.emplace_back("detector.obstacle_classes=[]");
  Run run{LoadCommon(cli, overrides), {}, {}};
  const DetectorSettings& detector = run.setup.settings.detector;
  run.model = FindModel(detector.model, detector.model_dir);
  const CameraProfile camera = LoadCameraProfile(ResolveCameraProfilePath(
      cli.Get("camera", run.setup.settings.camera.profile), run.setup.config_dir));
  run.options = YoloOptions::From(detector, &camera);
  ModuleLogger("detect")->info("model {} ({}), {} worker(s)", run.model.name,
                               run.model.cfg.string(), detector.workers);
  return run;
}

DetectionsCsvWriter OpenCsv(const fs::path& path) {
  try {
    return DetectionsCsvWriter(path);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
}

bool ShowProgress(const CommandLine& cli) {
  return !cli.Has("quiet") && (cli.Has("progress") || ProgressLine::StderrIsTerminal());
}

int DetectVideo(const CommandLine& cli) {
  if (!cli.Has("out")) throw UsageError("--video needs --out CSV");
  if (cli.Has("gt")) throw UsageError("--gt goes with --images");
  const int every = cli.GetInt("every", 1, 1, 1000000);
  Run run = Prepare(cli);

  std::optional<VideoFileReader> reader;
  try {
    VideoDecoderOptions decoder = VideoDecoderOptions::From(run.setup.settings.video);
    decoder.want_gray = false;
    reader.emplace(cli.Get("video"), decoder);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  DetectionsCsvWriter csv = OpenCsv(cli.Get("out"));
  std::optional<VideoFileWriter> annotated;
  if (cli.Has("annotated")) {
    annotated.emplace(cli.Get("annotated"), reader->width_px(), reader->height_px(),
                      std::max(1, static_cast<int>(std::lround(reader->fps()))));
  }

  DetectorPool pool(run.model, run.options, run.setup.settings.detector.workers);
  ProgressLine progress("frames", reader->frame_count_hint(), ShowProgress(cli));
  int64_t frames = 0, detections = 0;
  std::exception_ptr consumer_error;
  std::thread consumer([&] {
    std::vector<Detection> shown;  // boxes stay on screen until the next detected frame
    try {
      while (auto result = pool.Next()) {
        const bool detected = result->frame.index % every == 0;
        if (detected) shown = result->detections;
        for (const Detection& d : result->detections) csv.Write(d);
        detections += static_cast<int64_t>(result->detections.size());
        if (annotated) {
          DrawDetections(shown, result->frame.bgr);
          annotated->Write(result->frame.bgr);
        }
        progress.Update(++frames);
      }
    } catch (...) {
      consumer_error = std::current_exception();
      pool.Close();
      while (pool.Next()) {
      }
    }
  });
  while (auto frame = reader->Next()) {
    const bool detect = frame->index % every == 0;
    pool.Submit(std::move(*frame), detect);
  }
  pool.Close();
  consumer.join();
  if (consumer_error) std::rethrow_exception(consumer_error);
  progress.Finish();
  csv.Close();
  if (annotated) annotated->Close();

  const VideoDecoderStats& stats = reader->decoder_stats();
  std::printf("%lld frames, %lld detections -> %s\n", static_cast<long long>(frames),
              static_cast<long long>(detections), cli.Get("out").c_str());
  if (annotated) std::printf("annotated video -> %s\n", cli.Get("annotated").c_str());
  if (stats.decode_errors + stats.frames_dropped > 0) {
    std::printf("video: %llu decode errors, %llu damaged frames dropped\n",
                static_cast<unsigned long long>(stats.decode_errors),
                static_cast<unsigned long long>(stats.frames_dropped));
  }
  return kExitOk;
}

std::vector<fs::path> ImagesIn(const fs::path& folder) {
  std::error_code error;
  if (!fs::is_directory(folder, error)) throw InputError("not a folder: " + folder.string());
  std::vector<fs::path> images;
  for (const auto& entry : fs::directory_iterator(folder)) {
    std::string extension = entry.path().extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
    if (extension == ".jpg" || extension == ".jpeg" || extension == ".png" || extension == ".bmp") {
      images.push_back(entry.path());
    }
  }
  std::sort(images.begin(), images.end());
  return images;
}

void PrintScores(const DetectionScores& scores) {
  std::printf("%-14s %5s %5s %5s %9s %6s\n", "class", "tp", "fp", "missed", "precision", "recall");
  auto row = [](const ClassScore& s) {
    std::printf("%-14s %5d %5d %5d %9.2f %6.2f\n", s.class_name.c_str(), s.true_positives,
                s.false_positives, s.missed, s.precision(), s.recall());
  };
  for (const ClassScore& s : scores.per_class) row(s);
  row(scores.total);
}

int DetectImages(const CommandLine& cli) {
  if (cli.Has("annotated") || cli.Has("every")) {
    throw UsageError("--annotated and --every go with --video");
  }
  Run run = Prepare(cli);
  const std::vector<fs::path> images = ImagesIn(cli.Get("images"));
  std::vector<GroundTruthBox> truth;
  if (cli.Has("gt")) {
    try {
      truth = ReadGroundTruthCsv(cli.Get("gt"));
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());
    }
  }
  std::optional<DetectionsCsvWriter> csv;
  if (cli.Has("out")) csv.emplace(OpenCsv(cli.Get("out")));

  DetectorPool pool(run.model, run.options, run.setup.settings.detector.workers);
  std::thread producer([&] {
    for (size_t i = 0; i < images.size(); ++i) {
      cv::Mat image = cv::imread(images[i].string());
      if (image.empty()) ModuleLogger("detect")->warn("cannot read image {}", images[i].string());
      pool.Submit(Frame{.index = static_cast<int64_t>(i), .bgr = image});
    }
    pool.Close();
  });
  ProgressLine progress("images", static_cast<int64_t>(images.size()), ShowProgress(cli));
  std::map<std::string, std::vector<Detection>> by_image;
  int64_t done = 0;
  while (auto result = pool.Next()) {
    if (csv) {
      for (const Detection& d : result->detections) csv->Write(d);
    }
    by_image[images[static_cast<size_t>(result->frame.index)].filename().string()] =
        std::move(result->detections);
    progress.Update(++done);
  }
  producer.join();
  progress.Finish();
  if (csv) csv->Close();

  if (cli.Has("gt")) {
    std::vector<std::string> classes = run.setup.settings.detector.obstacle_classes;
    if (classes.empty()) classes = DefaultObstacleClasses();
    PrintScores(ScoreDetections(by_image, truth, {classes.begin(), classes.end()}));
  } else {
    size_t count = 0;
    for (const auto& [image, detections] : by_image) count += detections.size();
    std::printf("%zu images, %zu detections\n", images.size(), count);
  }
  return kExitOk;
}

int Body(const CommandLine& cli) {
  if (cli.Has("video") == cli.Has("images")) throw UsageError("give one of --video or --images");
  return cli.Has("video") ? DetectVideo(cli) : DetectImages(cli);
}

}  // namespace

int DetectCommand(const std::vector<std::string>& args) {
  return RunGuarded("amaius detect", Spec(), Body, args);
}

}  // namespace amaius
