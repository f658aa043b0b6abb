// How often yolo-fastest-1.1-xl (default detector settings) detects each built-in scene object
// when at least half of it is visible and it is nearer than 4 m: frames every 0.25 s of each
// scene's flight, a detection of the object's class with IoU >= 0.3 against its visible box.
#include <fmt/format.h>

#include <cstdio>
#include <opencv2/core/utility.hpp>

#include "core/coco_classes.h"
#include "core/settings.h"
#include "detect/detection_metrics.h"
#include "detect/yolo_detector.h"
#include "sim/distorted_camera.h"
#include "sim/image_effects.h"
#include "sim/object_visibility.h"
#include "sim/rasterizer.h"
#include "sim/scene_mesh.h"

namespace amaius {
namespace {

void Rates(const std::string& name, YoloDetector& detector) {
  const Scene scene = LoadScene(std::string(AMAIUS_SOURCE_DIR) + "/sim/scenes/" + name + ".yaml");
  const Mesh mesh = BuildSceneMesh(scene, ObjectPhotos(DataDir() / "detection"));
  const CameraProfile profile = LoadCameraProfile(ResolveCameraProfilePath("tello", DefaultConfigDir()));
  const DistortedCamera camera(profile);
  Rasterizer rasterizer(camera.canvas());
  ImageEffects effects({profile.width_px, profile.height_px}, {}, 1);
  const Flight flight(scene.flight, scene.wobble, 1);
  std::vector<int> seen(scene.objects.size(), 0), found(scene.objects.size(), 0);
  cv::Mat canvas, canvas_depth, bgr, depth;
  for (double t_s = 0; t_s < flight.duration_s(); t_s += 0.25) {
    const Eigen::Isometry3d pose = flight.At(t_s).world_from_body * profile.body_from_cam;
    rasterizer.Render(mesh, pose.inverse(), canvas, canvas_depth);
    camera.Distort(canvas, bgr);
    camera.DistortDepth(canvas_depth, depth);
    effects.Apply(t_s, {0, 0}, bgr);
    const auto detections = detector.Detect(bgr);
    for (const ObjectView& view : ViewObjects(scene, profile, pose, depth)) {
      if (view.visible_fraction < 0.5 || view.distance_m >= 4.0) continue;
      const std::string& class_name = scene.objects[static_cast<size_t>(view.object)].class_name;
      ++seen[static_cast<size_t>(view.object)];
      for (const Detection& d : detections) {
        if (d.class_name == class_name && IoU(d.box_px, view.box_px) >= 0.3) {
          ++found[static_cast<size_t>(view.object)];
          break;
        }
      }
    }
  }
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const std::string rate = !CocoClassId(scene.objects[i].class_name) ? "- (not a COCO class)"
                             : seen[i] ? fmt::format("{:.2f}", static_cast<double>(found[i]) / seen[i])
                                       : "- (never near and half visible)";
    std::printf("%-16s object %zu %-14s in view %4d  detected %4d  rate %s\n", name.c_str(), i,
                scene.objects[i].class_name.c_str(), seen[i], found[i], rate.c_str());
  }
}

}  // namespace
}  // namespace amaius

int main() {
  cv::setNumThreads(1);
  amaius::YoloDetector detector(amaius::FindModel("yolo-fastest-1.1-xl", ""),
                                amaius::YoloOptions::From(amaius::DetectorSettings{}));
  for (const char* scene : {"office_corridor", "lab_room", "narrow_passage"}) amaius::Rates(scene, detector);
  return 0;
}
